// Bundle budget: JS + CSS + wasm of dist/ (the served app), gzip. A guard against growth, not the
// goal: round 2 (import mapping, inspect, reliability, the en/zh report, design-axis 1.1) took the
// wasm from 275 KB to 445 KB gzip, so the limit was raised from 350 KB to 560 KB; issue 12's goal
// of 330 KB stays open (docs/performance.md "Wasm size" has the breakdown and the options measured).
// Round 2 session 2: 560 → 575 KB for issue 14's calibration check in the app (wasm `CalibrationCheck`
// with the adjustment, drift check and its result ≈ 14–16 KB gzip, the view and its texts ≈ 3 KB;
// the bundle was 569.0 KB with it after merging the import preview).
// Round 2 session 2, end: 575 → 605 KB. The merges of this session (typed results, steering,
// calibration check, import preview and presets) took the wasm to 529.4 KB gzip -9 and the bundle
// to 632.2 KB; one (de)serialisation of the project and of the import mapping instead of two
// brought them to 502.0 / 605.0 KB, the crate at opt-level 2 (8 % slower per cycle) to 495.4 /
// 597.5 KB (after merging main at 21:04); main at 21:11 (project editor calls) 600.3 KB. The
// crate went back to opt-level 3 (the solver's speed is issue 12's other goal): 607.3 KB, so the
// limit is 612 KB. Issue 12's
// target is 330 KB: not met, because no build flag closes a ~275 KB gap without slowing the
// solver (crate opt-level "s": 2.1× slower per cycle; `wasm-opt --converge`: −0.25 KB); it needs
// the structural cuts of docs/performance.md "Wasm size" (cold code in its own crate at
// opt-level z, the report as a lazily loaded second module).
// Round 2 session 3: 612 → 614 KB for issue 12's typed errors (every run, design-axis,
// calibration and import-mapping error as `{code, params}` with its en and zh text in the core's
// catalogue, the wasm Error carrying them): 607.3 → 613.6 KB, the wasm +8.2 KB (its ~95 templates
// ≈ 4.3 KB, the conversions the rest with the message constructors kept out of line), the app's JS
// −1.8 KB (its regex table of English messages and its own mapping-problem texts gone).
// Round 2 session 3 (branch `workers`): 612 → 620 KB for the run over two workers (issue 12's
// speed): the core's job codec (cycle jobs and the reader's accounting with every rejection reason,
// crate/src/pipeline/run/job_codec.rs), the split run (jobs.rs) and the steering on request
// (pipeline/steering_log.rs) add 10.5 KB gzip to the wasm, net of the per-cycle steering feed they
// replace (enableSteering, removed); web/src/jobs.ts and the engine's routing 1.5 KB of JS. The
// bundle was 607.3 KB before, 619.4 KB after (measured on the branch before merging the typed errors).
// Main at ddbb1c2 (typed errors + two workers): 625.0 KB; main at 5396f47 after merging `parse`
// (the reader hot path: ryu's float text, the fast line cutter): 639.3 KB, the wasm 528.2 → 542.4
// KB gzip (+14.3 KB, not accounted for in this file by that branch); main at 50a0c2c (typed
// mapping problems, the import preview's pickers): 640.8 KB. The limit is 642 KB so that main
// builds; measured by the `workers` branch, which adds 12.1 KB of it.
// Branch `msgs2` (issue 12: no English detail left in the project's, the profile's, the LandXML's and
// the time pattern's messages — typed ProjectInvalid, SyntaxError, CurveProblem, TimeFormatError and
// 26 en+zh templates): main's crate at 9003b9d 640.8 KB (wasm 543.9), this branch 644.3 KB (wasm
// 547.4, +3.5 KB gzip; the JS unchanged). The limit is 645 KB.
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';

const dir = process.argv[2] ?? '../dist';
const limit = 645 * 1000;
let total = 0;
const rows = [];
const walk = (d) => {
  for (const f of readdirSync(d)) {
    const p = join(d, f);
    if (statSync(p).isDirectory()) walk(p);
    else if (/\.(js|css|wasm)$/.test(f)) {
      const g = gzipSync(readFileSync(p), { level: 9 }).length;
      total += g;
      rows.push(`${(g / 1000).toFixed(1).padStart(8)} KB  ${p}`);
    }
  }
};
walk(dir);
console.log(rows.join('\n'));
console.log(`bundle (js+css+wasm, gzip): ${(total / 1000).toFixed(1)} KB of ${limit / 1000} KB`);
if (total > limit) {
  console.error('bundle budget exceeded');
  process.exit(1);
}
