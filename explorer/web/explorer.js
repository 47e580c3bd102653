// The explorer page: reads the controls, runs the model (MRBD, model.js) and draws the results.
// Ranges, defaults, units and enumeration items come from the model's variable table, so the page
// and the FMU cannot disagree about them. A classic script: the page works from file://.
(function () {
  "use strict";

  var OUTPUTS = ["battery.z", "battery.a", "mount.front.force", "mount.rear.force"];
  var DEBOUNCE_MS = 200;
  // The experiment when the model does not give one (the FMU's DefaultExperiment: 20 s, 1 ms).
  var DEFAULT_STOP_TIME = 20;
  var DEFAULT_OUTPUT_INTERVAL = 1e-3;
  // Frequencies of |T_b(f)|: log-spaced, around the paper's 1.4-4.2 Hz excitation band.
  var TB_F_MIN = 0.3;
  var TB_F_MAX = 30;
  var TB_POINTS = 300;
  // Display units of the variable table: value_in_display_unit = factor * value_in_unit
  // (the FMU's UnitDefinitions); a variable may carry its own displayFactor.
  var DISPLAY_FACTORS = {"km/h": 3.6, "mm": 1000, "mm/s": 1000, "cm3": 1e6, "deg": 180 / Math.PI};

  var PLOT_STYLE = {
    "battery.z": {title: "battery displacement battery.z", unit: "mm", scale: 1000, color: "#1f5fa8"},
    "battery.a": {title: "battery acceleration battery.a", unit: "m/s²", scale: 1, color: "#b3361b"},
    "mount.front.force": {title: "front mount force mount.front.force", unit: "N", scale: 1, color: "#2c7a3f"},
    "mount.rear.force": {title: "rear mount force mount.rear.force", unit: "N", scale: 1, color: "#7a4c9e"},
  };

  var state = {
    model: null,
    variables: {}, // name -> row of model.variables
    runs: 0,
    last: null, // {parameters, stopTime, outputInterval, result, figures, transmissibility, seconds}
    zoom: null, // [t0, t1] shared by the time plots, null for the whole run
    timer: null,
  };
  // For scripts and tests: the model, the last run and a way to run now.
  window.explorer = state;

  function $(id) {
    return document.getElementById(id);
  }

  // ---- the variable table ----

  function variable(name) {
    var v = state.variables[name];
    if (!v) throw new Error("the model has no variable " + name);
    return v;
  }

  function displayUnit(v) {
    return v.displayUnit || v.unit || "";
  }

  function displayFactor(v) {
    if (!v.displayUnit || v.displayUnit === v.unit) return 1;
    if (typeof v.displayFactor === "number") return v.displayFactor;
    var f = DISPLAY_FACTORS[v.displayUnit];
    if (f === undefined) throw new Error("no factor for display unit " + v.displayUnit + " of " + v.name);
    return f;
  }

  // A value in display units, rounded so that 20/3.6 m/s shows as 20 km/h.
  function toDisplay(v, si) {
    return Number((si * displayFactor(v)).toPrecision(12));
  }

  function itemValue(name, itemName) {
    var items = variable(name).items || [];
    for (var i = 0; i < items.length; i++) if (items[i].name === itemName) return items[i].value;
    throw new Error(name + " has no item " + itemName);
  }

  // Fills every control that names a variable: unit, bounds, default, description, items.
  function setUpControls() {
    var controls = document.querySelectorAll("[data-variable]");
    for (var i = 0; i < controls.length; i++) {
      var el = controls[i];
      var v = variable(el.dataset.variable);
      el.title = v.name + ": " + (v.description || "");
      var unitLabel = el.parentNode.querySelector(".unit");
      if (unitLabel) unitLabel.textContent = displayUnit(v) ? "[" + displayUnit(v) + "]" : "";
      if (el.tagName === "SELECT") {
        (v.items || []).forEach(function (item) {
          var option = document.createElement("option");
          option.value = String(item.value);
          option.textContent = item.name;
          option.title = item.description || "";
          el.appendChild(option);
        });
        el.value = String(v.start);
      } else {
        if (v.min !== null && v.min !== undefined) el.min = String(toDisplay(v, v.min));
        if (v.max !== null && v.max !== undefined) el.max = String(toDisplay(v, v.max));
        el.value = String(toDisplay(v, v.start));
      }
    }
    $("config").value = configOfDefaults();
    $("stop-time").value = String(state.model.defaultExperiment && state.model.defaultExperiment.stopTime ||
      DEFAULT_STOP_TIME);
    $("output-interval").textContent = String(outputInterval() * 1000);
  }

  // The configuration the model's defaults describe.
  function configOfDefaults() {
    if (variable("mount").start === itemValue("mount", "bolted")) return "bolted";
    return variable("control.mode").start === itemValue("control.mode", "semiActive") ? "semiActive" : "mre";
  }

  function outputInterval() {
    return state.model.defaultExperiment && state.model.defaultExperiment.stepSize || DEFAULT_OUTPUT_INTERVAL;
  }

  // The SI value of a numeric control; throws with the control's name if it is not a number.
  function readNumber(id) {
    var el = $(id);
    var text = el.value.trim();
    var x = Number(text);
    if (text === "" || !isFinite(x)) throw new Error(el.dataset.variable + ": enter a number");
    return x / displayFactor(variable(el.dataset.variable));
  }

  function readInteger(id) {
    var el = $(id);
    var x = Number(el.value.trim());
    if (el.value.trim() === "" || !Number.isInteger(x)) {
      throw new Error(el.dataset.variable + ": enter a whole number");
    }
    return x;
  }

  // The FMI parameters (SI) of the controls: only those the chosen configuration and road use,
  // the others keep the FMU's start values.
  function readParameters() {
    var config = $("config").value;
    var p = {speed: readNumber("speed")};
    if (config === "bolted") {
      p.mount = itemValue("mount", "bolted");
    } else {
      p.mount = itemValue("mount", "mre");
      p["control.mode"] = itemValue("control.mode", config === "semiActive" ? "semiActive" : "passive");
      if (config === "mre") p.current = readNumber("current");
    }
    var profile = Number($("road-profile").value);
    p["road.profile"] = profile;
    if (profile === itemValue("road.profile", "sine")) {
      p["road.amplitude"] = readNumber("road-amplitude");
      p["road.wavelength"] = readNumber("road-wavelength");
    } else if (profile === itemValue("road.profile", "iso8608")) {
      p["road.iso.class"] = Number($("road-iso-class").value);
      p["road.iso.seed"] = readInteger("road-iso-seed");
    } else {
      p["road.bump.height"] = readNumber("road-bump-height");
      p["road.bump.length"] = readNumber("road-bump-length");
    }
    return p;
  }

  function readStopTime() {
    var x = Number($("stop-time").value.trim());
    if (!(x > 0) || !isFinite(x)) throw new Error("stop time: enter a positive number of seconds");
    return x;
  }

  // Shows only the controls that the configuration and the road profile use.
  function showRelevantControls() {
    var config = $("config").value;
    var profileItem = (variable("road.profile").items || []).filter(function (it) {
      return String(it.value) === $("road-profile").value;
    })[0];
    var profile = profileItem ? profileItem.name : "";
    document.querySelectorAll("[data-for-config]").forEach(function (el) {
      el.hidden = el.dataset.forConfig !== config;
    });
    document.querySelectorAll("[data-for-profile]").forEach(function (el) {
      el.hidden = el.dataset.forProfile !== profile;
    });
  }

  // ---- the figures (as mrbd_validation.paper.scenarios.summarize: over every sample, t = 0 included) ----

  function peakToPeak(x) {
    var lo = Infinity, hi = -Infinity;
    for (var i = 0; i < x.length; i++) {
      if (x[i] < lo) lo = x[i];
      if (x[i] > hi) hi = x[i];
    }
    return hi - lo;
  }

  function peakAbs(x) {
    var m = 0;
    for (var i = 0; i < x.length; i++) m = Math.max(m, Math.abs(x[i]));
    return m;
  }

  function rms(x) {
    var s = 0;
    for (var i = 0; i < x.length; i++) s += x[i] * x[i];
    return Math.sqrt(s / x.length);
  }

  function figures(values) {
    return {
      "fig-ptp-z": peakToPeak(values["battery.z"]) * 1e3,
      "fig-rms-a": rms(values["battery.a"]),
      "fig-peak-a": peakAbs(values["battery.a"]),
      "fig-peak-front-force": peakAbs(values["mount.front.force"]),
      "fig-peak-rear-force": peakAbs(values["mount.rear.force"]),
    };
  }

  function showFigure(id, value, digits) {
    var el = $(id);
    el.dataset.value = String(value); // the shortest text that reads back as the same double
    el.textContent = isFinite(value) ? formatNumber(value, digits) : String(value);
  }

  function formatNumber(x, digits) {
    if (x === 0) return "0";
    var a = Math.abs(x);
    if (a >= 1e6 || a < 1e-3) return x.toExponential(digits - 1);
    return Number(x.toPrecision(digits)).toLocaleString("en-US", {maximumFractionDigits: 20, useGrouping: false});
  }

  // ---- running ----

  function schedule() {
    clearTimeout(state.timer);
    showRelevantControls();
    state.timer = setTimeout(run, DEBOUNCE_MS);
  }

  function showError(message) {
    var box = $("error");
    box.textContent = message;
    box.hidden = !message;
  }

  function run() {
    clearTimeout(state.timer);
    document.body.dataset.state = "running";
    try {
      var parameters = readParameters();
      var stopTime = readStopTime();
      var interval = outputInterval();
      var t0 = performance.now();
      var result = state.model.simulate({
        parameters: parameters,
        stopTime: stopTime,
        outputInterval: interval,
        outputs: OUTPUTS,
      });
      var seconds = (performance.now() - t0) / 1000;
      var figs = figures(result.values);
      var tb = transmissibility(parameters);
      state.last = {
        parameters: parameters,
        stopTime: stopTime,
        outputInterval: interval,
        result: result,
        figures: figs,
        seconds: seconds,
        transmissibility: tb,
      };
      showError("");
      Object.keys(figs).forEach(function (id) {
        showFigure(id, figs[id], 5);
      });
      showFigure("fig-simulation-time", seconds * 1000, 3);
      $("fig-simulation-time").dataset.value = String(seconds); // in s
      showMessages(result.messages || []);
      state.zoom = clampZoom(state.zoom, result.time);
      drawAll();
      state.runs += 1;
      document.body.dataset.runs = String(state.runs);
      document.body.dataset.state = "done";
    } catch (e) {
      // No figures or curves of an older run stay on show beside the error.
      state.last = null;
      document.querySelectorAll("#figures output").forEach(function (el) {
        el.dataset.value = "";
        el.textContent = "–";
      });
      drawAll();
      showMessages(e && e.messages || []); // what the model logged before it refused
      showError(e && e.message ? e.message : String(e));
      state.runs += 1;
      document.body.dataset.runs = String(state.runs);
      document.body.dataset.state = "error";
    }
  }

  function showMessages(messages) {
    $("message-count").textContent = String(messages.length);
    $("message-list").textContent = messages.join("\n");
  }

  function logSpace(a, b, n) {
    var f = new Float64Array(n);
    for (var i = 0; i < n; i++) f[i] = a * Math.pow(b / a, i / (n - 1));
    return f;
  }

  // The curves of |T_b(f)|: the configuration's (for semi-active, the passive extremes it switches
  // between) and the bolted pack's, at the same speed.
  function transmissibility(parameters) {
    var f = logSpace(TB_F_MIN, TB_F_MAX, TB_POINTS);
    var at = function (overrides, drop) {
      var p = Object.assign({}, parameters, overrides);
      drop.forEach(function (name) { delete p[name]; });
      return state.model.transmissibility({parameters: p}, f);
    };
    var curves = [];
    var mre = itemValue("mount", "mre");
    var current = variable("current");
    if (parameters.mount === mre && parameters["control.mode"] === itemValue("control.mode", "semiActive")) {
      curves.push({label: "MRE " + current.min + " A", values: at({current: current.min}, ["control.mode"]), color: "#d08a00"});
      curves.push({label: "MRE " + current.max + " A", values: at({current: current.max}, ["control.mode"]), color: "#b3361b"});
      $("transmissibility-note").textContent = "Semi-active: the controller switches the coils between " +
        current.min + " and " + current.max + " A; the linear analysis takes a fixed current, so both are shown.";
    } else if (parameters.mount === mre) {
      curves.push({label: "MRE " + parameters.current + " A", values: at({}, []), color: "#b3361b"});
      $("transmissibility-note").textContent = "Linearised about static equilibrium at the coil current; " +
        "road-referenced, 1/√2 at low frequency.";
    } else {
      $("transmissibility-note").textContent = "Linearised about static equilibrium; road-referenced, " +
        "1/√2 at low frequency.";
    }
    curves.push({label: "bolted", values: at({mount: itemValue("mount", "bolted")}, ["current", "control.mode"]),
      color: "#222", dash: curves.length ? [5, 3] : null});
    var excitation = parameters["road.profile"] === itemValue("road.profile", "sine") &&
      parameters.speed > 0 ? parameters.speed / parameters["road.wavelength"] : null;
    return {frequencies: f, curves: curves, excitation: excitation};
  }

  // ---- plotting (canvas, no library) ----

  var MARGIN = {left: 62, right: 12, top: 22, bottom: 30};

  function prepareCanvas(canvas) {
    var ratio = window.devicePixelRatio || 1;
    var w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * ratio) || canvas.height !== Math.round(h * ratio)) {
      canvas.width = Math.round(w * ratio);
      canvas.height = Math.round(h * ratio);
    }
    var ctx = canvas.getContext("2d");
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    ctx.clearRect(0, 0, w, h);
    ctx.font = "11px system-ui, sans-serif";
    return {ctx: ctx, w: w, h: h, pw: w - MARGIN.left - MARGIN.right, ph: h - MARGIN.top - MARGIN.bottom};
  }

  // About n round tick values covering [lo, hi].
  function niceTicks(lo, hi, n) {
    var span = hi - lo;
    if (!(span > 0)) return [lo];
    var raw = span / n;
    var mag = Math.pow(10, Math.floor(Math.log10(raw)));
    var step = [1, 2, 2.5, 5, 10].map(function (m) { return m * mag; }).filter(function (s) { return s >= raw; })[0];
    var ticks = [];
    for (var t = Math.ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) {
      ticks.push(Math.abs(t) < step * 1e-9 ? 0 : Number(t.toPrecision(12)));
    }
    return ticks;
  }

  function tickLabel(x) {
    var a = Math.abs(x);
    if (a !== 0 && (a >= 1e5 || a < 1e-3)) return x.toExponential(1).replace(".0e", "e");
    return String(Number(x.toPrecision(6)));
  }

  function drawFrame(g, xTicks, yTicks, xOf, yOf, title, xLabel) {
    var ctx = g.ctx;
    ctx.strokeStyle = "#e2e5ea";
    ctx.lineWidth = 1;
    ctx.fillStyle = "#555";
    ctx.textAlign = "center";
    ctx.textBaseline = "top";
    xTicks.forEach(function (t) {
      var x = Math.round(xOf(t)) + 0.5;
      ctx.beginPath();
      ctx.moveTo(x, MARGIN.top);
      ctx.lineTo(x, MARGIN.top + g.ph);
      ctx.stroke();
      if (t.label !== "") ctx.fillText(t.label, x, MARGIN.top + g.ph + 4);
    });
    ctx.textAlign = "right";
    ctx.textBaseline = "middle";
    yTicks.forEach(function (t) {
      var y = Math.round(yOf(t)) + 0.5;
      ctx.beginPath();
      ctx.moveTo(MARGIN.left, y);
      ctx.lineTo(MARGIN.left + g.pw, y);
      ctx.stroke();
      if (t.label !== "") ctx.fillText(t.label, MARGIN.left - 5, y);
    });
    ctx.strokeStyle = "#9aa1ab";
    ctx.strokeRect(MARGIN.left + 0.5, MARGIN.top + 0.5, g.pw, g.ph);
    ctx.fillStyle = "#222";
    ctx.textAlign = "left";
    ctx.textBaseline = "alphabetic";
    ctx.font = "600 12px system-ui, sans-serif";
    ctx.fillText(title, MARGIN.left, MARGIN.top - 7);
    ctx.font = "11px system-ui, sans-serif";
    ctx.textAlign = "right";
    ctx.fillStyle = "#555";
    ctx.fillText(xLabel, MARGIN.left + g.pw, MARGIN.top - 7);
  }

  // First index with time[i] >= t (time ascending).
  function lowerBound(time, t) {
    var lo = 0, hi = time.length;
    while (lo < hi) {
      var mid = (lo + hi) >> 1;
      if (time[mid] < t) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  }

  function clampZoom(zoom, time) {
    if (!zoom || !time.length) return null;
    var end = time[time.length - 1];
    var a = Math.max(zoom[0], time[0]), b = Math.min(zoom[1], end);
    return b > a ? [a, b] : null;
  }

  function drawTimePlot(canvas) {
    var g = prepareCanvas(canvas);
    var name = canvas.dataset.output;
    var style = PLOT_STYLE[name];
    if (!state.last) return;
    var time = state.last.result.time, y = state.last.result.values[name];
    var range = state.zoom || [time[0], time[time.length - 1]];
    var i0 = Math.max(0, lowerBound(time, range[0]) - 1);
    var i1 = Math.min(time.length, lowerBound(time, range[1]) + 1);
    var lo = Infinity, hi = -Infinity, i;
    for (i = i0; i < i1; i++) {
      var v = y[i] * style.scale;
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
    if (!(hi > lo)) {
      var pad = Math.abs(lo) * 0.1 || 1;
      lo -= pad;
      hi += pad;
    }
    var margin = (hi - lo) * 0.06;
    lo -= margin;
    hi += margin;
    var xOf = function (t) { return MARGIN.left + (t - range[0]) / (range[1] - range[0]) * g.pw; };
    var yOf = function (v) { return MARGIN.top + (hi - v) / (hi - lo) * g.ph; };
    var labelled = function (ticks) { return ticks.map(function (t) { var o = new Number(t); o.label = tickLabel(t); return o; }); };
    var xTicks = labelled(niceTicks(range[0], range[1], Math.max(2, Math.floor(g.pw / 80))));
    var yTicks = labelled(niceTicks(lo, hi, Math.max(3, Math.floor(g.ph / 22))));
    drawFrame(g, xTicks, yTicks, xOf, yOf, style.title + " [" + style.unit + "]", "time [s]");
    var ctx = g.ctx;
    ctx.save();
    ctx.beginPath();
    ctx.rect(MARGIN.left, MARGIN.top, g.pw, g.ph);
    ctx.clip();
    ctx.strokeStyle = style.color;
    ctx.lineWidth = 1.2;
    ctx.beginPath();
    if (i1 - i0 <= 4 * g.pw) {
      for (i = i0; i < i1; i++) {
        if (i === i0) ctx.moveTo(xOf(time[i]), yOf(y[i] * style.scale));
        else ctx.lineTo(xOf(time[i]), yOf(y[i] * style.scale));
      }
    } else {
      // Many samples per pixel column: draw each column's extent, so no peak is lost.
      var column = null, cmin = 0, cmax = 0, first = true;
      var flush = function () {
        var x = MARGIN.left + column + 0.5;
        if (first) { ctx.moveTo(x, yOf(cmax)); first = false; } else ctx.lineTo(x, yOf(cmax));
        ctx.lineTo(x, yOf(cmin));
      };
      for (i = i0; i < i1; i++) {
        var c = Math.floor((time[i] - range[0]) / (range[1] - range[0]) * g.pw);
        var s = y[i] * style.scale;
        if (c !== column) {
          if (column !== null) flush();
          column = c;
          cmin = cmax = s;
        } else {
          if (s < cmin) cmin = s;
          if (s > cmax) cmax = s;
        }
      }
      if (column !== null) flush();
    }
    ctx.stroke();
    ctx.restore();
    var sel = canvas._selection;
    if (sel) {
      ctx.fillStyle = "rgba(31, 95, 168, 0.15)";
      ctx.fillRect(Math.min(sel[0], sel[1]), MARGIN.top, Math.abs(sel[1] - sel[0]), g.ph);
    }
  }

  function drawLogPlot(canvas) {
    var g = prepareCanvas(canvas);
    var tb = state.last && state.last.transmissibility;
    if (!tb) return;
    var f = tb.frequencies;
    var lo = Infinity, hi = -Infinity;
    tb.curves.forEach(function (c) {
      for (var i = 0; i < c.values.length; i++) {
        if (c.values[i] > 0 && c.values[i] < lo) lo = c.values[i];
        if (c.values[i] > hi) hi = c.values[i];
      }
    });
    if (!(hi > lo)) { lo = 0.1; hi = 10; }
    var ly0 = Math.floor(Math.log10(lo)), ly1 = Math.ceil(Math.log10(hi));
    if (ly1 === ly0) ly1 += 1;
    var lx0 = Math.log10(f[0]), lx1 = Math.log10(f[f.length - 1]);
    var xOf = function (x) { return MARGIN.left + (Math.log10(x) - lx0) / (lx1 - lx0) * g.pw; };
    var yOf = function (v) { return MARGIN.top + (ly1 - Math.log10(v)) / (ly1 - ly0) * g.ph; };
    var decadeTicks = function (a, b, inside) {
      var ticks = [];
      for (var d = Math.floor(a); d <= Math.ceil(b); d++) {
        for (var m = 1; m < 10; m++) {
          var x = m * Math.pow(10, d);
          if (!inside(x)) continue;
          var o = new Number(x);
          o.label = m === 1 ? tickLabel(x) : "";
          ticks.push(o);
        }
      }
      return ticks;
    };
    var xTicks = decadeTicks(lx0, lx1, function (x) { return x >= f[0] * (1 - 1e-9) && x <= f[f.length - 1] * (1 + 1e-9); });
    var yTicks = decadeTicks(ly0, ly1, function (v) { return v >= Math.pow(10, ly0) * (1 - 1e-9) && v <= Math.pow(10, ly1) * (1 + 1e-9); });
    if (ly1 - ly0 > 4) yTicks = yTicks.filter(function (t) { return t.label !== ""; });
    drawFrame(g, xTicks, yTicks, xOf, yOf, "|T_b(f)| [1]", "frequency [Hz]");
    var ctx = g.ctx;
    ctx.save();
    ctx.beginPath();
    ctx.rect(MARGIN.left, MARGIN.top, g.pw, g.ph);
    ctx.clip();
    if (tb.excitation && tb.excitation >= f[0] && tb.excitation <= f[f.length - 1]) {
      ctx.strokeStyle = "#9aa1ab";
      ctx.setLineDash([2, 3]);
      ctx.beginPath();
      ctx.moveTo(xOf(tb.excitation), MARGIN.top);
      ctx.lineTo(xOf(tb.excitation), MARGIN.top + g.ph);
      ctx.stroke();
    }
    tb.curves.forEach(function (c) {
      ctx.strokeStyle = c.color;
      ctx.lineWidth = 1.5;
      ctx.setLineDash(c.dash || []);
      ctx.beginPath();
      for (var i = 0; i < f.length; i++) {
        var v = Math.max(c.values[i], Math.pow(10, ly0 - 1));
        if (i === 0) ctx.moveTo(xOf(f[i]), yOf(v));
        else ctx.lineTo(xOf(f[i]), yOf(v));
      }
      ctx.stroke();
    });
    ctx.restore();
    // Legend, top right inside the frame.
    ctx.font = "11px system-ui, sans-serif";
    ctx.textAlign = "right";
    ctx.textBaseline = "middle";
    var y = MARGIN.top + 12;
    var entries = tb.curves.slice();
    if (tb.excitation) entries.push({label: "excitation v/λ", color: "#9aa1ab", dash: [2, 3]});
    entries.forEach(function (c) {
      var x = MARGIN.left + g.pw - 8;
      ctx.fillStyle = "#222";
      ctx.fillText(c.label, x - 26, y);
      ctx.strokeStyle = c.color;
      ctx.lineWidth = 1.5;
      ctx.setLineDash(c.dash || []);
      ctx.beginPath();
      ctx.moveTo(x - 22, y);
      ctx.lineTo(x, y);
      ctx.stroke();
      y += 15;
    });
    ctx.setLineDash([]);
  }

  function drawAll() {
    document.querySelectorAll("canvas.time-plot").forEach(drawTimePlot);
    drawLogPlot($("plot-transmissibility"));
  }

  // Drag across a time plot to zoom all four in time; double-click to zoom out.
  function attachZoom(canvas) {
    var timeAt = function (px) {
      var time = state.last.result.time;
      var range = state.zoom || [time[0], time[time.length - 1]];
      var pw = canvas.clientWidth - MARGIN.left - MARGIN.right;
      return range[0] + (px - MARGIN.left) / pw * (range[1] - range[0]);
    };
    var xIn = function (e) {
      var r = canvas.getBoundingClientRect();
      return Math.min(Math.max(e.clientX - r.left, MARGIN.left), canvas.clientWidth - MARGIN.right);
    };
    canvas.addEventListener("mousedown", function (e) {
      if (!state.last || e.button !== 0) return;
      canvas._selection = [xIn(e), xIn(e)];
      e.preventDefault();
    });
    window.addEventListener("mousemove", function (e) {
      if (!canvas._selection) return;
      canvas._selection[1] = xIn(e);
      drawTimePlot(canvas);
    });
    window.addEventListener("mouseup", function (e) {
      var sel = canvas._selection;
      if (!sel) return;
      sel[1] = xIn(e);
      canvas._selection = null;
      if (Math.abs(sel[1] - sel[0]) >= 4) {
        var a = timeAt(Math.min(sel[0], sel[1])), b = timeAt(Math.max(sel[0], sel[1]));
        state.zoom = b > a ? [a, b] : state.zoom;
      }
      drawAll();
    });
    canvas.addEventListener("dblclick", function () {
      state.zoom = null;
      drawAll();
    });
  }

  // ---- start ----

  function start(model) {
    state.model = model;
    model.variables.forEach(function (v) {
      state.variables[v.name] = v;
    });
    setUpControls();
    showRelevantControls();
    var form = $("controls");
    form.addEventListener("input", schedule);
    form.addEventListener("change", schedule);
    document.querySelectorAll("canvas.time-plot").forEach(attachZoom);
    var resizeTimer = null;
    window.addEventListener("resize", function () {
      clearTimeout(resizeTimer);
      resizeTimer = setTimeout(drawAll, 100);
    });
    state.run = run;
    run();
  }

  function fail(e) {
    showError("The model could not be loaded: " + (e && e.message ? e.message : String(e)));
    document.body.dataset.state = "error";
  }

  try {
    window.MRBD.load().then(start).catch(fail);
  } catch (e) {
    fail(e);
  }
})();
