// ONNX Runtime as a user would run our exported PyTorch reference (issue 19, item 6): the CPU
// provider, 1 intra-op and 1 inter-op thread, sequential execution, all graph optimisations.
// For each file of the export's manifest (training/trajmicro_train/export_onnx.py) it checks the
// output against PyTorch's, then times `repeats` runs after a warm-up (median and 10th/90th
// percentile, as trajmicro_train.timing does). Prints JSON; exits 1 when an output differs from
// PyTorch's by more than the tolerance. With a model name (mcsgcn, uniedge) only that model's
// files run.
//   node scripts/onnxruntime-timing.js <export dir> [repeats] [tolerance] [model]
// The package comes from npm (scripts/onnxruntime-timing.sh installs it under build/onnxruntime).
'use strict';
const fs = require('fs');
const path = require('path');
const ort = require('onnxruntime-node');

function readFloats(file) {
  const bytes = fs.readFileSync(file);
  return new Float32Array(bytes.buffer, bytes.byteOffset, bytes.length / 4);
}

function percentile(sorted, q) {
  const at = (sorted.length - 1) * q;
  const lo = Math.floor(at), hi = Math.ceil(at);
  return sorted[lo] + (sorted[hi] - sorted[lo]) * (at - lo);
}

async function main() {
  const [dir, repeatsArg, toleranceArg, onlyModel] = process.argv.slice(2);
  if (!dir) {
    console.error('usage: node scripts/onnxruntime-timing.js <export dir> [repeats] [tolerance] [model]');
    process.exit(2);
  }
  const repeats = Number(repeatsArg || 200);
  const tolerance = Number(toleranceArg || 1e-4);
  const manifest = JSON.parse(fs.readFileSync(path.join(dir, 'manifest.json'), 'utf8'));
  const options = {intraOpNumThreads: 1, interOpNumThreads: 1, executionMode: 'sequential',
                   graphOptimizationLevel: 'all', executionProviders: ['cpu']};
  const results = [];
  let ok = true;
  for (const e of manifest.entries.filter((entry) => !onlyModel || entry.model === onlyModel)) {
    const session = await ort.InferenceSession.create(path.join(dir, e.onnx), options);
    const feeds = {};
    for (const input of e.inputs) {
      feeds[input.name] = new ort.Tensor('float32', readFloats(path.join(dir, input.file)), input.shape);
    }
    const torchOutput = readFloats(path.join(dir, e.torch_output));
    const output = (await session.run(feeds))[e.output_name].data;
    let maxDifference = output.length === torchOutput.length ? 0 : Infinity;
    for (let i = 0; i < torchOutput.length && i < output.length; ++i) {
      const d = Math.abs(output[i] - torchOutput[i]);
      maxDifference = d > maxDifference || Number.isNaN(d) ? d : maxDifference;
    }
    const matches = maxDifference <= tolerance;
    ok = ok && matches;
    for (let i = 0; i < Math.max(5, repeats / 10); ++i) await session.run(feeds);
    const ms = [];
    for (let i = 0; i < repeats; ++i) {
      const began = process.hrtime.bigint();
      await session.run(feeds);
      ms.push(Number(process.hrtime.bigint() - began) / 1e6);
    }
    ms.sort((a, b) => a - b);
    results.push({model: e.model, agents: e.agents, max_abs_difference_to_torch: maxDifference, matches_torch: matches,
                  median_ms: percentile(ms, 0.5), p10_ms: percentile(ms, 0.1), p90_ms: percentile(ms, 0.9)});
  }
  const version = require('onnxruntime-node/package.json').version;
  console.log(JSON.stringify({onnxruntime: version, node: process.version, threads: 1, repeats, tolerance,
                              weights: manifest.weights, results}, null, 2));
  process.exit(ok ? 0 : 1);
}

main().catch((error) => {
  console.error(error);
  process.exit(2);
});
