// MRBDHalfCar in the browser: the FMU's model and instance core compiled to
// WebAssembly (explorer/src/), loaded from the base64 in model-wasm.js
// (var MRBD_WASM_BASE64, written by explorer/build.sh). A classic script, so
// the page works from file:// with no network; it defines window.MRBD.
//
//   MRBD.load() -> Promise<Model>
//   model.variables            MRBDHalfCar's variable table: [{name, valueReference, causality,
//                              variability, type, unit, displayUnit, displayFactor, start, min, max,
//                              description, items: [{name, value, description}] for enumerations}]
//                              (displayFactor: value in displayUnit = displayFactor * value)
//   model.variable(name)       one row of the table, or undefined
//   model.simulate({parameters: {"speed": 5.5556, "mount": 2, ...}, stopTime: 20, outputInterval: 1e-3,
//                   outputs: ["battery.z", ...]})
//       -> {time: Float64Array, values: {name: Float64Array}, messages: [string]}
//   model.transmissibility({parameters}, frequenciesHz) -> Float64Array   |T_b(f)|
//       road-referenced (docs/linear-analysis.md), of the linear model at the `current` parameter;
//       semi-active: at the on-off law's rest command, 1 A on both coils (explorer/src/session.rs);
//       control.mode = external throws (its currents come from the inputs)
//
// Parameters are FMI names with SI values; an Enumeration also takes an item's
// name ("mre"). A refused value throws an Error with the model's own message
// (error.messages: what was logged before). The run is what an FMI 2.0
// Co-Simulation importer (fmpy) does: set the parameters, initialise at t = 0
// with the stop time, one step per output interval, the outputs read at t = 0
// and after each step.
(function (root) {
  "use strict";

  var DEFAULT_OUTPUTS = ["battery.z", "battery.a", "mount.front.force", "mount.rear.force"];

  function bytesFromBase64(text) {
    var binary = root.atob(text);
    var bytes = new Uint8Array(binary.length);
    for (var i = 0; i < binary.length; i++) {
      bytes[i] = binary.charCodeAt(i);
    }
    return bytes;
  }

  function Model(module, instance) {
    this.module = module;
    this.exports = instance.exports;
    var h = this.exports.mrbd_new();
    try {
      this.exports.mrbd_variables(h);
      this.variables = JSON.parse(this._text(h));
    } finally {
      this.exports.mrbd_delete(h);
    }
    this._byName = {};
    for (var i = 0; i < this.variables.length; i++) {
      this._byName[this.variables[i].name] = this.variables[i];
    }
  }

  Model.prototype.variable = function (name) {
    return Object.prototype.hasOwnProperty.call(this._byName, name) ? this._byName[name] : undefined;
  };

  Model.prototype._text = function (h) {
    var e = this.exports;
    var bytes = new Uint8Array(e.memory.buffer, e.mrbd_text_ptr(h), e.mrbd_text_len(h));
    return new TextDecoder().decode(bytes);
  };

  Model.prototype._messages = function (h) {
    this.exports.mrbd_messages(h);
    return JSON.parse(this._text(h));
  };

  // Throws the handle's message as an Error, with the messages logged so far.
  Model.prototype._fail = function (h) {
    var error = new Error(this._text(h));
    error.messages = this._messages(h);
    throw error;
  };

  // An item's name to its value for an Enumeration; everything else as a number.
  Model.prototype._value = function (name, value) {
    var v = this.variable(name);
    if (typeof value === "string" && v && v.items) {
      for (var i = 0; i < v.items.length; i++) {
        if (v.items[i].name === value) {
          return v.items[i].value;
        }
      }
    }
    if (typeof value === "boolean") {
      return value ? 1 : 0;
    }
    return Number(value);
  };

  // A new session (handle) with `parameters` set; the caller deletes it.
  Model.prototype._session = function (parameters) {
    var e = this.exports;
    var h = e.mrbd_new();
    var encoder = new TextEncoder();
    try {
      var names = Object.keys(parameters || {});
      for (var i = 0; i < names.length; i++) {
        var name = encoder.encode(names[i]);
        var ptr = e.mrbd_alloc(Math.max(name.length, 1));
        new Uint8Array(e.memory.buffer, ptr, name.length).set(name);
        var status = e.mrbd_set_by_name(h, ptr, name.length, this._value(names[i], parameters[names[i]]));
        e.mrbd_free(ptr, Math.max(name.length, 1));
        if (status !== 0) {
          this._fail(h);
        }
      }
    } catch (error) {
      e.mrbd_delete(h);
      throw error;
    }
    return h;
  };

  // The exports return errors and never panic; should the module trap all the same (a
  // WebAssembly.RuntimeError), its memory may be inconsistent, so a fresh instance replaces it.
  Model.prototype._guard = function (call) {
    try {
      return call.call(this);
    } catch (error) {
      if (error instanceof WebAssembly.RuntimeError) {
        this.exports = new WebAssembly.Instance(this.module, {}).exports;
        throw new Error("the model stopped (" + error.message + "); it has been restarted");
      }
      throw error;
    }
  };

  Model.prototype.simulate = function (options) {
    return this._guard(function () {
      return this._simulate(options);
    });
  };

  Model.prototype.transmissibility = function (options, frequenciesHz) {
    return this._guard(function () {
      return this._transmissibility(options, frequenciesHz);
    });
  };

  Model.prototype._simulate = function (options) {
    options = options || {};
    var e = this.exports;
    var stopTime = options.stopTime === undefined ? 20 : Number(options.stopTime);
    var interval = options.outputInterval === undefined ? 1e-3 : Number(options.outputInterval);
    var outputs = options.outputs || DEFAULT_OUTPUTS;
    var vrs = outputs.map(function (name) {
      var v = this.variable(name);
      if (!v) {
        throw new Error("MRBDHalfCar has no variable called \"" + name + "\"");
      }
      return v.valueReference;
    }, this);
    var h = this._session(options.parameters);
    var vrPtr = e.mrbd_alloc(Math.max(4 * vrs.length, 4));
    try {
      new Uint32Array(e.memory.buffer, vrPtr, vrs.length).set(vrs);
      if (e.mrbd_run(h, stopTime, interval, vrPtr, vrs.length) !== 0) {
        this._fail(h);
      }
      var rows = e.mrbd_result_rows(h);
      var base = e.mrbd_result_ptr(h);
      // Copies: the views die with the handle (and with any growth of the memory).
      var column = function (k) {
        return new Float64Array(e.memory.buffer, base + 8 * k * rows, rows).slice();
      };
      var values = {};
      for (var k = 0; k < outputs.length; k++) {
        values[outputs[k]] = column(k + 1);
      }
      return {time: column(0), values: values, messages: this._messages(h)};
    } finally {
      e.mrbd_free(vrPtr, Math.max(4 * vrs.length, 4));
      e.mrbd_delete(h);
    }
  };

  Model.prototype._transmissibility = function (options, frequenciesHz) {
    var e = this.exports;
    var f = Float64Array.from(frequenciesHz);
    var n = f.length;
    var h = this._session((options || {}).parameters);
    var bytes = Math.max(8 * n, 8);
    var fPtr = e.mrbd_alloc(bytes);
    var outPtr = e.mrbd_alloc(bytes);
    try {
      new Float64Array(e.memory.buffer, fPtr, n).set(f);
      if (e.mrbd_transmissibility(h, fPtr, n, outPtr) !== 0) {
        this._fail(h);
      }
      return new Float64Array(e.memory.buffer, outPtr, n).slice();
    } finally {
      e.mrbd_free(fPtr, bytes);
      e.mrbd_free(outPtr, bytes);
      e.mrbd_delete(h);
    }
  };

  var loading = null;

  root.MRBD = {
    DEFAULT_OUTPUTS: DEFAULT_OUTPUTS.slice(),
    load: function () {
      if (!loading) {
        if (typeof root.MRBD_WASM_BASE64 !== "string") {
          return Promise.reject(new Error("model-wasm.js is not loaded (MRBD_WASM_BASE64 is missing)"));
        }
        loading = WebAssembly.instantiate(bytesFromBase64(root.MRBD_WASM_BASE64), {}).then(function (r) {
          return new Model(r.module, r.instance);
        });
      }
      return loading;
    },
  };
})(typeof window !== "undefined" ? window : globalThis);
