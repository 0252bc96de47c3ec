"""eval-protocols.sh's table: argv = split, then one `trajmicro eval --json` output per row, each
file named <row>_<protocol>_<sampler>.json."""
import json
import os
import sys

split, files = sys.argv[1], sys.argv[2:]
runs = [json.load(open(f)) for f in files]
first = runs[0]["splits"][split]
print(f"{runs[0]['model']}, {split} test split ({first['windows']} windows, {first['agents']} agents), metres, "
      f"mean ± std over seeds {runs[0]['seed']}..{runs[0]['seed'] + runs[0]['seeds'] - 1}, generated code")
print()
print("| protocol | sampler | K | best-of-K ADE | best-of-K FDE | mean-of-K ADE | mean traj. ADE | mean traj. FDE |")
print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |")
for path, run in zip(files, runs):
    _, protocol, sampler = os.path.basename(path)[:-len(".json")].split("_")
    m = run["splits"][split]

    def cell(key):
        return f"{m[key]:.3f} ± {m.get(key + '_std', 0.0):.3f}"

    print(f"| {protocol} | {sampler} | {run['samples']} | "
          f"{cell('best_of_k.ade')} | {cell('best_of_k.fde')} | {m['mean_of_k.ade']:.3f} | "
          f"{cell('mean_traj.ade')} | {cell('mean_traj.fde')} |")
