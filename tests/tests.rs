mod a{} 
