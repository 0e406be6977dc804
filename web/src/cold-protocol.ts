// Messages between cold.ts and the cold module's worker (cold-worker.ts).
import type { CsvFiles, RunInput } from './pipeline';
import type { CalibrationInput, CalibrationProgress, CalibrationResult } from './calibration';
import type { WireError } from './core-error';

export type ColdToWorker =
  | { type: 'init'; wasm: ArrayBuffer }
  /** the JSON export of a run's inputs (runJsonExport) */
  | { type: 'json'; req: number; input: RunInput }
  /** the results and residuals CSVs of a run's inputs (runCsvExport) */
  | { type: 'csv'; req: number; input: RunInput }
  /** the HTML report of a run's inputs (runReport) in `lang` */
  | { type: 'report'; req: number; input: RunInput; lang?: string }
  /** the calibration check (calibration.ts) of the project and the two logs */
  | { type: 'calibrate'; req: number; input: CalibrationInput };

export type ColdFromWorker =
  | { type: 'ready' }
  | ({ type: 'failed' } & WireError)
  | { type: 'blob'; req: number; blob: Blob }
  | { type: 'csv'; req: number; files: CsvFiles }
  | { type: 'calibration-progress'; req: number; progress: CalibrationProgress }
  | { type: 'calibration'; req: number; result: CalibrationResult }
  | ({ type: 'error'; req: number } & WireError);
