// Runs the explorer's model (model.js + model-wasm.js of a built site folder)
// in node, for tests/test_explorer_model.py. Reads one JSON job from stdin:
//   {site, runs: [{parameters, stopTime, outputInterval, outputs}],
//    transmissibility: [{parameters, frequencies}], repeat}
// and writes JSON to stdout: {runs: [{time, values, messages, seconds} | {error}],
// transmissibility: [[...] | {error}]}; `seconds` is the best of `repeat` runs.
"use strict";
const fs = require("fs");
const path = require("path");
const vm = require("vm");

function load(site) {
  for (const file of ["model-wasm.js", "model.js"]) {
    vm.runInThisContext(fs.readFileSync(path.join(site, file), "utf8"), {filename: file});
  }
  return globalThis.MRBD.load();
}

function attempt(f) {
  try {
    return f();
  } catch (error) {
    return {error: String(error.message || error)};
  }
}

async function main() {
  const job = JSON.parse(fs.readFileSync(0, "utf8"));
  const model = await load(job.site);
  const repeat = Math.max(1, job.repeat || 1);
  const runs = (job.runs || []).map((run) =>
    attempt(() => {
      let best = Infinity;
      let out;
      for (let i = 0; i < repeat; i++) {
        const t0 = process.hrtime.bigint();
        out = model.simulate(run);
        best = Math.min(best, Number(process.hrtime.bigint() - t0) / 1e9);
      }
      const values = {};
      for (const [name, column] of Object.entries(out.values)) {
        values[name] = Array.from(column);
      }
      return {time: Array.from(out.time), values, messages: out.messages, seconds: best};
    })
  );
  const transmissibility = (job.transmissibility || []).map((t) =>
    attempt(() => Array.from(model.transmissibility({parameters: t.parameters}, t.frequencies)))
  );
  // JSON keeps every double exactly (shortest round-trip form).
  process.stdout.write(JSON.stringify({runs, transmissibility}));
}

main().catch((error) => {
  process.stderr.write(String(error.stack || error) + "\n");
  process.exit(1);
});
