// The Logs tab's parts that the first screen does not need: the import preview (view-import.ts)
// and the calibration check (view-calibration.ts), with their texts (the import preview's are
// added to i18n.ts's dictionaries here) and styles. A chunk of its own, loaded when the Logs tab
// is first shown (view-logs.ts `loadLogParts`), precached by the service worker and inlined in
// the single-file build (docs/performance.md "Round 2 session 4: the first load").
import { addTexts } from './i18n';
import { IMPORT_EN, IMPORT_ZH } from './i18n-import';

addTexts({ en: IMPORT_EN, zh: IMPORT_ZH });

export { importSection } from './view-import';
export { calibrationCard } from './view-calibration';
