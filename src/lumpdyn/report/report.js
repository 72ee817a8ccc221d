/* lumpdyn report: draws every figure of the JSON block "lumpdyn-figures" with plotly.js.
   "plot" figures go straight to Plotly.newPlot; "modes" figures are animated wireframes with a
   mode selector, play/pause buttons and an amplitude slider.  window.lumpdynRendered turns true
   once every figure is drawn (window.lumpdynRenderMs: performance.now() at that moment). */
(function () {
  "use strict";
  window.lumpdynScriptMs = performance.now();
  var AX = ["x", "y", "z"];
  var figs = JSON.parse(document.getElementById("lumpdyn-figures").textContent);
  var config = {displaylogo: false, responsive: true};

  function segments(rows, p) {
    var out = new Array(rows.length * 3);
    for (var i = 0; i < rows.length; i++) {
      out[3 * i] = p[rows[i][0]];
      out[3 * i + 1] = p[rows[i][1]];
      out[3 * i + 2] = null;
    }
    return out;
  }

  function positions(f, m, amp, phase) {
    var c = Math.cos(phase), s = Math.sin(phase), mode = f.modes[m], out = {};
    AX.forEach(function (a) {
      var base = f.xyz[a], re = mode.re[a], im = mode.im ? mode.im[a] : null, p = new Array(base.length);
      for (var i = 0; i < base.length; i++) p[i] = base[i] + amp * (re[i] * c - (im ? im[i] * s : 0));
      out[a] = p;
    });
    return out;
  }

  function moving(f, p) {
    var upd = {x: [], y: [], z: []};
    f.groups.forEach(function (g) { AX.forEach(function (a) { upd[a].push(segments(g.rows, p[a])); }); });
    if (f.masses) AX.forEach(function (a) { upd[a].push(f.masses.rows.map(function (r) { return p[a][r]; })); });
    return upd;
  }

  function modeViewer(el, f) {
    el.innerHTML = "<div class='controls'><label>mode <select class='mode'></select></label> " +
      "<button type='button' class='play'>&#9654; play</button> <button type='button' class='pause'>&#10074;&#10074; pause</button> " +
      "<label>amplitude <input class='amp' type='range' min='0' max='" + f.amplitude_max + "' step='0.05' value='1'></label> " +
      "<span class='modeinfo'></span></div><div class='plot'></div>";
    var plot = el.querySelector(".plot"), select = el.querySelector("select.mode");
    var slider = el.querySelector("input.amp"), info = el.querySelector(".modeinfo");
    f.modes.forEach(function (m, k) {
      var o = document.createElement("option");
      o.value = k; o.textContent = m.title; select.appendChild(o);
    });
    var state = {mode: 0, phase: 0, scale: 1, playing: false, busy: false, t0: 0, phase0: 0};
    var all = [];
    f.groups.forEach(function (g) { all = all.concat(g.rows); });
    var traces = [{type: "scatter3d", mode: "lines", name: "undeformed", hoverinfo: "skip", opacity: 0.5,
      line: {color: "#8a8a8a", width: 2}, x: segments(all, f.xyz.x), y: segments(all, f.xyz.y), z: segments(all, f.xyz.z)}];
    f.groups.forEach(function (g) {
      traces.push({type: "scatter3d", mode: "lines", name: g.name, hoverinfo: "skip",
        line: {color: g.color, width: g.width, dash: g.dash ? "dash" : "solid"}, x: [], y: [], z: []});
    });
    if (f.masses) traces.push({type: "scatter3d", mode: "markers", name: f.masses.name || "masses",
      text: f.masses.text, hoverinfo: "text", marker: {size: f.masses.size, color: f.masses.color || "#222222",
      opacity: 0.85, line: {width: 0}}, x: [], y: [], z: []});
    // two invisible corner points span the fixed ranges, so aspectmode "data" (the box of the
    // data) is the box of the ranges: equal scales that do not change while the shape moves
    traces.push({type: "scatter3d", mode: "markers", name: "frame", showlegend: false, hoverinfo: "skip",
      marker: {size: 1, opacity: 0}, x: [f.ranges[0][0], f.ranges[0][1]], y: [f.ranges[1][0], f.ranges[1][1]],
      z: [f.ranges[2][0], f.ranges[2][1]]});
    var idx = [];
    for (var i = 1; i < traces.length - 1; i++) idx.push(i);
    var p0 = moving(f, positions(f, 0, f.amplitude, 0));
    idx.forEach(function (t, j) { AX.forEach(function (a) { traces[t][a] = p0[a][j]; }); });
    var r = f.ranges;
    var layout = {height: f.height || 520, margin: {l: 0, r: 0, t: 10, b: 0}, showlegend: true,
      legend: {x: 0, y: 1, bgcolor: "rgba(255,255,255,0.6)"}, uirevision: "keep",
      scene: {aspectmode: "data", camera: f.camera || {eye: {x: -1.15, y: -1.35, z: 0.75}},
        xaxis: {title: {text: "x [m]"}, range: r[0], autorange: false},
        yaxis: {title: {text: "y [m]"}, range: r[1], autorange: false},
        zaxis: {title: {text: "z [m]"}, range: r[2], autorange: false}}};

    function draw() {
      if (state.busy) return Promise.resolve();
      state.busy = true;
      el.dataset.phase = state.phase.toFixed(4);
      return Plotly.restyle(plot, moving(f, positions(f, state.mode, f.amplitude * state.scale, state.phase)), idx)
        .then(function () { state.busy = false; }, function (e) { state.busy = false; console.error(String(e)); });
    }
    function frame(now) {
      if (!state.playing) return;
      state.phase = state.phase0 + 2 * Math.PI * (now - state.t0) / (f.period_ms || 1600);
      draw().then(function () { requestAnimationFrame(frame); });
    }
    function showInfo() { info.textContent = f.modes[state.mode].info || ""; }
    el.querySelector(".play").addEventListener("click", function () {
      if (state.playing) return;
      state.playing = true; el.dataset.playing = "1";
      state.t0 = performance.now(); state.phase0 = state.phase;
      requestAnimationFrame(frame);
    });
    el.querySelector(".pause").addEventListener("click", function () { state.playing = false; el.dataset.playing = "0"; });
    select.addEventListener("change", function () { state.mode = +select.value; showInfo(); draw(); });
    slider.addEventListener("input", function () { state.scale = +slider.value; draw(); });
    showInfo();
    return Plotly.newPlot(plot, traces, layout, config);
  }

  var jobs = figs.map(function (f) {
    var el = document.getElementById(f.id);
    if (f.kind === "modes") return modeViewer(el, f);
    return Plotly.newPlot(el, f.data, f.layout, Object.assign({}, config, f.config || {}));
  });
  Promise.all(jobs).then(function () {
    requestAnimationFrame(function () {
      window.lumpdynRenderMs = performance.now();
      window.lumpdynRendered = true;
    });
  }, function (err) { console.error("lumpdyn report: a figure failed to draw: " + err); });
})();
