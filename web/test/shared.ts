import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

/** The project's shared/ folder: $SHIELDPOSE_SHARED, else beside the repository (as CI lays it
 * out), else /work/shared. */
export const SHARED = (() => {
  if (process.env.SHIELDPOSE_SHARED) return process.env.SHIELDPOSE_SHARED.replace(/\/?$/, '/');
  const beside = fileURLToPath(new URL('../../../shared/', import.meta.url));
  return existsSync(beside) ? beside : '/work/shared/';
})();
export const PAPER = `${SHARED}drives/paper_example/`;
