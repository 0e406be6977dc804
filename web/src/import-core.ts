// The import preview's calls of the cold module on the main thread (cold.ts, loaded when a preview
// is first opened; previewLog, importPresets): small synchronous calls on the first rows of a log.
// The rule is the core's (crate/src/pipeline/preview.rs).
import { loadColdModule } from './cold';
import type { CoreMessage, ParamValue } from './core';

export type LogKey = 'total_station' | 'inclinometer';

/** One rejected row (crate/src/pipeline/preview.rs PreviewProblem). */
export interface PreviewProblem { line: number; column: string; code: string; reason: string; params: Record<string, ParamValue> }
export interface PreviewRow {
  line: number;
  read?: { time: string; point?: string; xyz_m?: [number, number, number]; reading_deg?: [number, number] };
  problem?: PreviewProblem;
}
export interface ColumnInfo { number: number; name: string | null; role: string | null }
export interface Preview {
  inspection: {
    log: LogKey; delimiter: string; decimal: string; header: boolean; header_line?: number;
    columns: ColumnInfo[]; rows: number; measuring_order?: string[];
    first_rows: { line: number; fields?: string[]; problem?: string }[];
  };
  guess: (string | null)[];
  rows_read: number;
  rows_clean: number;
  problems: PreviewProblem[];
  rows: PreviewRow[];
  /** problems of the mapping itself, at their key paths (crate/src/pipeline/import.rs MappingError) */
  mapping_errors: { key: string; code: string; reason: string; params: Record<string, string>; message?: CoreMessage }[];
  /** why reading stopped: `detail` is the core's typed message (run.*) */
  failure?: { code: string; message: string; detail?: CoreMessage };
  project_used: boolean;
  project_error?: string;
}
export interface Preset { id: string; log: LogKey; name: { en: string; zh: string }; fixture: string | null; mapping: Record<string, unknown> }

interface Core {
  previewLog(bytes: Uint8Array, file: string, log: string, projectJson: string, axes?: string | null): Preview;
  importPresets(): Preset[];
}

/** The cold module on the main thread, with the preview's calls. */
const load = async (): Promise<Core> => (await loadColdModule()) as unknown as Core;

/** `file`: the log's name, as the core's messages name it. */
export async function previewLog(bytes: Uint8Array, file: string, log: LogKey, projectJson: string, axes: 'north_east' | 'east_north'): Promise<Preview> {
  return (await load()).previewLog(bytes, file, log, projectJson, axes);
}

export async function importPresets(): Promise<Preset[]> {
  return (await load()).importPresets();
}

/** The first part of a log for the preview: up to 512 KiB, cut after its last full line. */
export async function logHead(f: Blob): Promise<Uint8Array> {
  const max = 512 * 1024;
  const b = new Uint8Array(await f.slice(0, max).arrayBuffer());
  if (f.size <= max) return b;
  let end = b.length;
  while (end > 0 && b[end - 1] !== 0x0a && b[end - 1] !== 0x0d) end--;
  return end > 0 ? b.subarray(0, end) : b;
}
