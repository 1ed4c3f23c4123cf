// hybridnav batch report: a sortable episode table, histograms, and a replay of each failure.
"use strict";

function hnReport() {
  const report = JSON.parse(document.getElementById("hn-report").textContent);
  const failures = JSON.parse(document.getElementById("hn-failures").textContent);
  const rows = report.episodes;
  const table = document.getElementById("hn-table");
  const columns = [
    ["index", "#"], ["outcome", "outcome"], ["verdict", "verdict"], ["path_length_m", "path [m]"],
    ["sim_time_s", "time [s]"], ["min_clearance_m", "min clearance [mm]"], ["steps", "steps"], ["map", "map"],
  ];
  let sortKey = "index", sortUp = true;
  const fmt = (k, v) => v === null || v === undefined ? "—"
    : k === "min_clearance_m" ? (1000 * v).toFixed(2)
    : typeof v === "number" && !Number.isInteger(v) ? v.toFixed(4) : String(v);
  function render() {
    // Missing values last whichever the direction.
    const sorted = rows.slice().sort((a, b) => {
      const x = a[sortKey], y = b[sortKey];
      const xm = x === null || x === undefined, ym = y === null || y === undefined;
      if (xm || ym) return xm === ym ? 0 : xm ? 1 : -1;
      const c = x === y ? 0 : x < y ? -1 : 1;
      return sortUp ? c : -c;
    });
    table.innerHTML = "";
    const head = table.createTHead().insertRow();
    columns.forEach(([k, label]) => {
      const th = document.createElement("th");
      th.textContent = label + (k === sortKey ? (sortUp ? " ▲" : " ▼") : "");
      th.dataset.key = k;
      th.addEventListener("click", () => { sortUp = k === sortKey ? !sortUp : true; sortKey = k; render(); });
      head.appendChild(th);
    });
    const body = table.createTBody();
    sorted.forEach((e) => {
      const tr = body.insertRow();
      tr.dataset.index = e.index;
      const failed = e.outcome !== "reached" || e.verdict === "collision";
      if (failed) tr.className = "hn-failed";
      columns.forEach(([k]) => { tr.insertCell().textContent = fmt(k, e[k]); });
      if (failed && failures[String(e.index)]) {
        const cell = tr.insertCell();
        const a = document.createElement("a");
        a.href = "#"; a.textContent = "replay"; a.className = "hn-replay-link";
        a.addEventListener("click", (ev) => { ev.preventDefault(); open(e.index); });
        cell.appendChild(a);
      }
    });
    document.body.dataset.sortedBy = sortKey + (sortUp ? ":up" : ":down");
    document.body.dataset.firstRow = sorted.length ? sorted[0].index : "";
  }
  function open(index) {
    const root = document.getElementById("hn-replay");
    root.dataset.minTime = failures[String(index)].min_clearance_time;
    const replay = hnReplay(root, failures[String(index)]);
    document.body.dataset.replaying = index;
    root.scrollIntoView();
    return replay;
  }
  function histogram(id, values, label, k) {
    const c = document.getElementById(id), g = c.getContext("2d");
    const v = values.filter((x) => x !== null && isFinite(x)).map((x) => x * k);
    g.fillStyle = "#fff"; g.fillRect(0, 0, c.width, c.height);
    g.fillStyle = "#333"; g.font = "12px sans-serif"; g.fillText(label, 8, 14);
    if (!v.length) return;
    const lo = v.reduce((a, b) => Math.min(a, b)), hi = v.reduce((a, b) => Math.max(a, b)), bins = 30;
    const w = (hi - lo) / bins || 1;
    const counts = new Array(bins).fill(0);
    v.forEach((x) => counts[Math.min(bins - 1, Math.floor((x - lo) / w))]++);
    const top = counts.reduce((a, b) => Math.max(a, b));
    counts.forEach((n, i) => {
      const h = (n / top) * (c.height - 40);
      g.fillStyle = "#1e5adc";
      g.fillRect(10 + i * ((c.width - 20) / bins), c.height - 20 - h, (c.width - 20) / bins - 1, h);
    });
    g.fillStyle = "#555"; g.font = "10px sans-serif";
    g.fillText(lo.toPrecision(4), 10, c.height - 6);
    g.fillText(hi.toPrecision(4), c.width - 50, c.height - 6);
  }
  render();
  histogram("hn-hist-path", rows.filter((e) => e.outcome === "reached").map((e) => e.path_length_m), "path length of reached runs [m]", 1);
  histogram("hn-hist-clearance", rows.map((e) => e.min_clearance_m), "minimum clearance [mm]", 1000);
  const hash = new URLSearchParams(location.hash.slice(1));
  if (hash.has("sort")) {
    // Through the header's own click: once to sort by it (ascending), again for `desc`.
    const key = hash.get("sort");
    const click = () => { const th = table.querySelector(`th[data-key="${key}"]`); if (th) th.dispatchEvent(new MouseEvent("click")); };
    if (key !== sortKey) click();
    if (hash.get("order") === "desc") click();
  }
  if (hash.has("replay")) {
    const link = table.querySelector(`tr[data-index="${hash.get("replay")}"] .hn-replay-link`);
    if (link) link.dispatchEvent(new MouseEvent("click", { bubbles: true }));
    if (hash.has("selftest") && document.body.dataset.replaying) {
      // Open the replay a second time (the first one retires) and check its controls.
      hnSelfTest(open(Number(hash.get("replay"))), document.getElementById("hn-replay"));
    }
    if (hash.has("t") && document.body.dataset.replaying) {
      document.getElementById("hn-slider").value = String(Math.round(Number(hash.get("t")) / failures[hash.get("replay")].dt));
      document.getElementById("hn-slider").dispatchEvent(new Event("input"));
    }
  }
  document.body.dataset.ready = "1";
}
