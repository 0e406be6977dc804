// English and Simplified Chinese. Accessible names in the English UI are exact (tests use them).

import { core, coreLoaded, type CoreMessage } from './core';
import { messageOf, type Failure } from './core-error';
import type { IMPORT_EN } from './i18n-import';

export type Lang = 'en' | 'zh';

const en = {
  'app.title': 'ShieldPose',
  'app.subtitle': 'TBM shield attitude',
  'lang.label': 'Language',
  'action.newProject': 'New project',
  'action.loadExample': 'Load paper example',
  'tab.project': 'Project',
  'tab.logs': 'Logs',
  'tab.results': 'Results',
  'tab.export': 'Export',
  'project.file': 'Project file',
  'project.import': 'Import a project JSON',
  'project.name': 'Project name',
  'project.calibration': 'Calibration survey',
  'project.tail': 'Tail (m)',
  'project.head': 'Head (m)',
  'project.prisms': 'Prisms (m)',
  'project.prismName': 'Name',
  'project.addPrism': 'Add prism',
  'project.removePrism': 'Remove prism {name}',
  'project.inclCal': 'Inclinometer calibration readings',
  'project.omega_p': 'ω_p (deg)',
  'project.omega_s': 'ω_s (deg)',
  'project.theta': 'θ (deg)',
  'project.ts': 'Total-station precision',
  'project.isotropic': 'Isotropic',
  'project.polar': 'Polar',
  'project.sigma_mm': 'σ (mm)',
  'project.station': 'Station (m)',
  'project.sigma_hz': 'σ Hz (″)',
  'project.sigma_v': 'σ V (″)',
  'project.sigma_d': 'σ d (mm)',
  'project.sigma_ppm': 'σ d (ppm)',
  'project.robust': 'Robust estimate and outliers',
  'project.k0': 'k0',
  'project.k1': 'k1',
  'project.start': 'Start',
  'project.start.median': 'median',
  'project.start.mean': 'mean (paper)',
  'project.covariance': 'Covariance',
  'project.cov.m': 'M-sandwich',
  'project.cov.paper': 'paper (eq. 11)',
  'project.minSamples': 'Min. samples',
  'project.maxGap': 'Max. gap (s)',
  'project.margin': 'Window margin (s)',
  'project.alpha': 'α',
  'project.exclude': 'Exclude outlying prisms',
  'project.model': 'Model',
  'project.model2': '2 (rigorous)',
  'project.model1': '1 (axes parallel)',
  'project.paperValues': 'Paper values',
  'project.defaults': 'Defaults',
  'project.derived': 'Derived shield frame',
  'project.length': 'Shield length L',
  'project.calPitch': 'Calibration pitch β',
  'project.azimuth': 'Axis azimuth γ0',
  'project.shieldCoords': 'Prism shield coordinates (m)',
  'project.valid': 'The project is valid.',
  'project.invalid': '{n} field(s) need attention.',
  'project.imported': 'Imported {name}.',
  'project.importError': 'Project file not loaded: {msg}',
  'project.importErrorAt': 'Project file not loaded: {key}: {msg}',
  'axisInfo.reading': 'Reading the design axis…',
  'axisInfo.failed': 'The design axis cannot be read:',
  'axisInfo.landxml': "LandXML alignment '{name}': chainage {from} to {to} m (file unit {unit}).",
  'axisInfo.table': 'Point table: chainage {from} to {to} m (file unit {unit}).',
  'axisInfo.profile': ' Profile from chainage {from} to {to} m.',
  'axisInfo.planOnly': ' No profile: plan only (no vertical deviation).',
  'axisInfo.others': 'Other alignments in the file ({n}): ',
  'project.noFrame': 'Enter tail, head and prism coordinates to see the shield frame.',
  'logs.ts': 'Total station log',
  'logs.incl': 'Inclinometer log',
  'logs.drop': 'Drop a file here or choose one',
  'logs.axis': 'Design axis',
  'logs.axisHint': 'Optional: LandXML 1.2 or a chainage,x,y,z table; adds chainage, deviations and alarms.',
  'logs.axisRemove': 'Remove design axis',
  'logs.rings': 'Rings file',
  'logs.ringsHint': 'Optional, with a design axis: adds the ring table. Columns:',
  'logs.ringsNeedAxis': 'The rings file is used only with a design axis: choose one to get the ring table.',
  'logs.ringsRemove': 'Remove rings file',
  'logs.none': 'No file',
  'logs.solve': 'Solve',
  'logs.cancel': 'Cancel',
  'logs.needFiles': 'Choose both logs first.',
  'logs.needProject': 'Fix the project first.',
  'logs.reading': 'Reading {phase}: {pct} % — {rows} rows/s, {mb} MB/s',
  'logs.phase.ts': 'total station',
  'logs.phase.incl': 'inclinometer',
  'logs.solving': 'Solving cycles…',
  'logs.cyclesProgress': '{n} of {m} cycles solved',
  'logs.done': 'Solved {n} cycles in {s} s.',
  'logs.cancelled': 'Cancelled.',
  'logs.summary': 'Import summary',
  'logs.file': 'File',
  'logs.read': 'Rows read',
  'logs.accepted': 'Accepted',
  'logs.rejected': 'Rejected',
  'logs.outside': 'Outside any cycle',
  'logs.byReason': 'Rejected rows by reason',
  'logs.column': 'Column',
  'logs.reason': 'Reason',
  'logs.count': 'Rows',
  'logs.rejectedRows': 'Rejected rows',
  'logs.line': 'Line',
  'logs.cycles': 'Cycles found',
  'logs.cycleErrors': 'Cycles that failed',
  'logs.noRejected': 'No rejected rows.',
  'logs.engineMain': 'Running on the main thread (no worker available here).',
  'results.table': 'Cycle results',
    'results.none': 'No results yet: choose logs and press Solve.',
  'results.shown': '{n} of {m} cycles',
  'results.pages': 'Result pages',
  'results.rowsOf': 'rows {a}–{b} of {n}',
  'results.pageFirst': 'First rows',
  'results.pagePrev': 'Previous rows',
  'results.pageNext': 'Next rows',
  'results.pageLast': 'Last rows',
  'results.cycle': 'Cycle',
  'results.time': 'Time',
  'results.status': 'Status',
  'results.prisms': 'Prisms',
  'results.incl': 'Incl. samples',
  'results.tail': 'Tail X / Y / Z (m)',
  'results.head': 'Head X / Y / Z (m)',
  'results.pitch': 'Pitch (°)',
  'results.roll': 'Roll (°)',
  'results.yaw': 'Yaw (°)',
  'results.sdTail': 'σ tail (mm)',
  'results.sdHead': 'σ head (mm)',
  'results.sigma0': 'σ0',
  'results.flagged': 'Flagged',
  'quality.mdb': 'MDB',
  'quality.extTail': 'Ext. tail (mm)',
  'quality.extHead': 'Ext. head (mm)',
  'quality.global': 'Global test: σ0² = {s2}, bounds [{lo}, {hi}] (redundancy {r}):',
  'quality.passed': 'passed',
  'quality.failed': 'failed',
  'quality.unchecked': 'Warning: {n} observation(s) hardly checked by the others (redundancy number below {r}); an error in them would go undetected:',
  'quality.uncheckedChip': 'Unchecked',
  'quality.sep': ', ',
  'quality.legend': 'MDB: the smallest error in an observation that its w-test (|w| > {c}) at significance α = {alpha} finds with 80 % power (δ0 = {d0}), in the observation\'s unit. Ext. tail/head: the shift of tail and head that an error of that size would cause (linearised).',
  'quality.planTitle': 'Standard ellipses in plan (1σ)',
  'quality.north': 'N',
  'quality.planScale': 'Ellipses drawn ×{k}: scale bar {mm} mm. North up.',
  'quality.planAria': 'Standard ellipses in plan of cycle {c}: {list}.',
  'quality.planItem': '{m}: semi-axes {a} mm and {b} mm, major axis at azimuth {az}°',
  'quality.planNone': 'No standard ellipses for this cycle.',
  'results.chainage': 'Chainage tail / head (m)',
  'results.devTail': 'Tail H / V dev. (mm)',
  'results.devHead': 'Head H / V dev. (mm)',
  'results.alarm': 'Alarm',
  'results.alarmOn': 'alarm',
  'results.plotAngles': 'Pitch and roll (°)',
  'results.plotYaw': 'Yaw (°)',
  'results.plotPos': 'Tail and head change since the first cycle (mm; ΔY on the right axis)',
  'results.residuals': 'Residuals of cycle {c}',
  'results.residualsTable': 'Residuals',
  'results.selectCycle': 'Select a cycle to see its residuals.',
  'results.noResiduals': 'No residuals for this cycle.',
  'results.observation': 'Observation',
  'results.unit': 'Unit',
  'results.residual': 'Residual',
  'results.w': 'w',
  'results.redundancy': 'Redundancy',
  'results.excludedObs': 'excluded',
  'results.flaggedObs': 'flagged',
  'results.samples': 'Inclinometer samples of cycle {c}',
  'results.plotDevH': 'Horizontal deviation along chainage (mm)',
  'results.plotDevV': 'Vertical deviation along chainage (mm)',
  'results.devLegend': 'Tail dashed, head solid; green band: ±{tol} mm tolerance; red rings: alarm cycles; amber: selected cycle (tail to head).',
  'results.devSummaryH': 'Horizontal',
  'results.devSummaryV': 'Vertical',
  'results.devSummary': '{w} deviation of tail and head of {n} cycles along chainage, tolerance ±{tol} mm; alarm cycles: {a}.',
  'results.devNone': 'none',
  'guide.title': 'Guidance',
  'guide.titleCycle': 'Guidance — cycle {c}',
  'guide.head': 'Head',
  'guide.tail': 'Tail',
  'guide.roll': 'Roll',
  'guide.pitch': 'Pitch',
  'guide.yaw': 'Yaw',
  'guide.alarm': 'ALARM',
  'guide.axisH': 'H right +',
  'guide.axisV': 'V up +',
  'guide.units': 'deviation from the design axis (mm)',
  'guide.colH': 'H (mm)',
  'guide.colV': 'V (mm)',
  'guide.colCh': 'Chainage (m)',
  'guide.outside': 'outside the design axis',
  'guide.noAxis': 'No design axis loaded: load one on the Logs tab to see the deviations.',
  'guide.noAxisCycle': 'No design-axis deviations for this cycle.',
  'guide.legend': 'Square: ±{tol} mm tolerance. Bars: ±1σ. Line from tail to head.',
  'guide.aria': 'Guidance of cycle {c}',
  'guide.ariaMark': '{m} at chainage {ch} m: horizontal {h} mm, vertical {v} mm (σ {sh} / {sv} mm)',
  'guide.ariaOutside': '{m} outside the design axis',
  'guide.ariaTol': 'tolerance ±{tol} mm',
  'cloud.x': 'pitch reading (°)',
  'cloud.y': 'roll reading (°)',
  'cloud.full': 'full weight: {n}',
  'cloud.down': 'down-weighted: {n}',
  'cloud.rejected': 'rejected: {n}',
  'cloud.estimate': 'estimate {p}°, {r}°',
  'cloud.ellipse': '95 % ellipse {a}″ × {b}″',
  'cloud.notKept': 'Samples not kept for this cycle.',
  'cloud.noRobust': 'No robust inclinometer estimate for this cycle.',
  'cloud.aria': 'Inclinometer samples of cycle {c}: {n} samples, {full} full weight, {down} down-weighted, {rej} rejected; estimate pitch {p}°, roll {r}°; 95 % ellipse semi-axes {a}″ and {b}″',
  'cloud.ariaNoSamples': 'Inclinometer estimate of cycle {c}: pitch {p}°, roll {r}°; 95 % ellipse semi-axes {a}″ and {b}″; samples not kept',
  'status.ok': 'ok',
  'status.prisms-only': 'prisms only',
  'status.prism-excluded': 'prism excluded',
  'status.error': 'error',
  'status.errorReason': 'error: {reason}',
  'export.results': 'Download results CSV',
  'export.residuals': 'Download residuals CSV',
  'export.report': 'Download report',
  'export.messages': 'Download log messages',
  'export.json': 'Download results JSON',
  'results.oldSaved': 'The results saved by an older version of the app cannot be shown: press Solve again.',
  'export.jsonMaking': 'Making the JSON export…',
  'export.csvMaking': 'Making the CSV file…',
  'export.csvFailed': 'The CSV file failed: {msg}',
  'export.jsonFailed': 'The JSON export failed: {msg}',
  'export.reportMaking': 'Making the report…',
  'export.reportFailed': 'The report failed: {msg}',
  'cold.loading': 'Loading the report and design-axis module…',
  'export.project': 'Download project JSON',
  'export.offline': 'Download offline single-file app',
  'export.noResults': 'Solve first to export results.',
  'export.data': 'Data on this device',
  'export.clear': 'Clear all data',
  'export.clearConfirm': 'Delete the project, logs and results stored on this device?',
  'export.cleared': 'All data cleared.',
  'export.storage': 'The project, the logs and the last results are kept on this device and survive a reload.',
  'example.loaded': 'Paper example loaded and solved.',
  'action.print': 'Print',
  'action.undo': 'Undo',
  'theme.label': 'Theme',
  'theme.auto': 'Auto',
  'theme.light': 'Light',
  'theme.dark': 'Dark',
  'theme.contrast': 'High contrast',
  'undo.newProject': 'New project started. The previous project, logs and results were set aside.',
  'undo.example': 'The paper example replaced your project, logs and results.',
  'undo.restored': 'The previous project, logs and results are back.',
  'example.badge': 'Example data',
  'example.note': 'These results come from the built-in paper example, not from your drive.',
  'example.droppedOnImport': "The example's logs and design axis were removed: choose your own logs.",
  'example.droppedAxis': "The example's design axis was removed: it does not belong to your logs.",
  'project.start.hint': 'Enter the calibration survey, or import a project file.',
  'project.tolerance': 'Alarm tolerance (mm)',
  'project.help.k0': 'Huber weights: residuals up to k0·σ keep full weight (paper: 1.5).',
  'project.help.k1': 'Residuals beyond k1·σ get weight 0; between k0 and k1 they are down-weighted (paper: 3.0).',
  'project.help.alpha': 'Significance level of the w-test that flags a prism (0.001: 1 false alarm in 1000).',
  'project.help.tolerance': 'A cycle is an alarm when the head or tail is more than this far from the design axis, horizontally or vertically.',
  'logs.failedCleared': 'The run failed: {msg} The previous results were removed.',
  'results.failed': 'No results: the last run failed ({msg}).',
  'results.filter': 'Show cycles',
  'results.filter.all': 'All cycles',
  'results.filter.problem': 'Not ok or flagged',
  'results.filter.alarm': 'Alarm (outside tolerance)',
  'results.timeZone': 'Time ({zone})',
  'results.cycleNav': 'Arrow keys move between cycles',
  'guide.latest': 'Latest',
  'guide.latestLabel': 'Show the latest cycle',
  'guide.following': 'Following the latest cycle.',
  'guide.notFollowing': 'Showing an earlier cycle.',
  'guide.lastCycle': 'Last cycle {c}: {time}, {age}.',
  'guide.time': 'Time: {time}',
  'age.ago': '{d} ago',
  'age.future': 'in the future',
  'age.now': 'less than a minute ago',
  'age.d': '{n} d',
  'age.h': '{n} h',
  'age.m': '{n} min',
  'plot.pitch': 'pitch',
  'plot.roll': 'roll',
  'plot.yaw': 'yaw',
  'plot.tail': 'tail',
  'plot.head': 'head',
  'plot.tailD': 'tail Δ{a}',
  'plot.headD': 'head Δ{a}',
  'plot.right': '(right axis)',
  'plot.time': 'time ({zone})',
  'plot.seconds': 'time (s)',
  'plot.chainage': 'chainage (m)',
  'plot.mm': 'mm',
  'plot.summary': '{title}: {n} cycles from {a} to {b}; {ranges}.',
  'plot.range': '{s} from {lo} to {hi}',
  'plot.canvas': 'Plot: {title}',
  'err.cycle': 'cycle {c}: {reason}',
  'obs.inclPitch': 'inclinometer pitch',
  'obs.inclRoll': 'inclinometer roll',
  // steering (docs/steering.md)
  'steer.title': 'Steering: the next rings',
  'steer.right': 'Steer right {r} mm/m over the next {ring} m ring ({m} mm/m per m).',
  'steer.left': 'Steer left {r} mm/m over the next {ring} m ring ({m} mm/m per m).',
  'steer.up': 'Steer up {r} mm/m over the next {ring} m ring ({m} mm/m per m).',
  'steer.down': 'Steer down {r} mm/m over the next {ring} m ring ({m} mm/m per m).',
  'steer.hold': 'Hold the course during the next {ring} m ring.',
  'steer.none': 'No correction in this plane (outside the axis or the profile).',
  'steer.rejoin': 'Back on the axis after {m} m ({k} rings).',
  'steer.noRejoin': 'No correction curve (the head is outside the axis).',
  'steer.computing': 'Steering: reading the saved logs again to compute it…',
  'steer.feasible': 'Within the project’s steering limits.',
  'steer.infeasible': 'Not possible within the project’s steering limits in the set distance: the curve shown is the quickest at the limit.',
  'steer.legend': 'Amber arrows on the crosshair: where to steer during the next ring (number: change of direction over the ring, mm/m). Prognosis: the head if the shield keeps its course (±1σ); correction: the head along the curve back to the axis. Deviations in mm, right and up positive.',
  'steer.tableLabel': 'Prognosis and correction curve per ring ahead',
  'steer.k': 'Ring',
  'steer.ahead': 'Ahead m',
  'steer.progH': 'Prognosis H',
  'steer.progV': 'Prognosis V',
  'steer.corrH': 'Correction H',
  'steer.corrV': 'Correction V',
  'steer.steerH': 'Steer H mm/m/m',
  'steer.steerV': 'Steer V mm/m/m',
  'steer.plotLegend': 'Selected cycle: dotted, the head’s prognosis keeping its course; amber dashed, the correction curve back to the axis.',
  'rings.title': 'Rings ({n})',
  'rings.legend': 'Per ring: its cycles, the deviations of tail and head at the ring’s end (H / V mm; beyond ±{tol} mm in bold), alarm cycles, the head’s prognosis at its last cycle and the distance back to the axis (! beyond the steering limits).',
  'rings.none': 'No ring has a solved cycle.',
  'rings.ring': 'Ring',
  'rings.chainage': 'Chainage m',
  'rings.cycles': 'Cycles',
  'rings.tail': 'Tail H / V',
  'rings.head': 'Head H / V',
  'rings.alarms': 'Alarms',
  'rings.prog': 'Prognosis H / V',
  'rings.rejoin': 'Rejoin m',
  'project.steering': 'Steering (with a design axis)',
  'project.ringLength': 'Ring length (m)',
  'project.aheadRings': 'Rings ahead (k)',
  'project.minRadius': 'Minimum radius (m)',
  'project.maxMmPerM': 'Maximum steering (mm/m per m)',
  'project.help.ringLength': 'Length of one lining ring; the prognosis and the correction are given ring by ring. Default 1.5 m.',
  'project.help.aheadRings': 'How many rings ahead the prognosis reaches, and within how many rings the correction should rejoin the axis. Default 5.',
  'project.help.minRadius': 'The tightest curve the shield may steer; empty: no limit. The stricter of this and the maximum steering applies.',
  'project.help.maxMmPerM': 'The largest change of direction per metre of advance (2 mm/m per m = radius 500 m); empty: no limit.',
} as const;

export type BaseKey = keyof typeof en;
export type Key = BaseKey | keyof typeof IMPORT_EN;


/** The texts by language. Chinese is filled in by `loadLang` (its base texts are a chunk of
 * their own, i18n-zh.ts: an English first load does not fetch them), the import preview's texts
 * (i18n-import.ts, both languages) by `addTexts` when its chunk arrives (view-logs-parts.ts);
 * until then, and for a key it lacks, `t` gives the English text, or the key. */
export const DICTS: Record<Lang, Record<Key, string>> = { en: { ...en } as Record<Key, string>, zh: {} as Record<Key, string> };

/** Adds a lazily loaded view's texts (e.g. the import preview's, i18n-import.ts). */
export function addTexts(texts: Record<Lang, Partial<Record<Key, string>>>) {
  Object.assign(DICTS.en, texts.en);
  Object.assign(DICTS.zh, texts.zh);
}

let zhLoading: Promise<void> | null = null;
/** The core's Chinese message texts (i18n-zh.ts), once loaded; the core they were given to. */
let coreZh: { templates: string; words: string } | null = null;
let coreZhGiven: unknown = null;

/** Makes `lang`'s texts available (Chinese: loads i18n-zh.ts once); call before `setLang`. */
export function loadLang(lang: Lang): Promise<void> {
  if (lang !== 'zh') return Promise.resolve();
  zhLoading ??= import('./i18n-zh').then((m) => {
    Object.assign(DICTS.zh, m.ZH);
    coreZh = m.CORE_ZH;
  }, (e: unknown) => {
    zhLoading = null;
    throw e;
  });
  return zhLoading;
}

let current: Lang = 'en';

export function setLang(l: Lang) {
  current = l;
}
export function getLang(): Lang {
  return current;
}

export function t(key: Key, args?: Record<string, string | number>, lang: Lang = current): string {
  let s: string = DICTS[lang][key] ?? DICTS.en[key] ?? key;
  if (args) for (const [k, v] of Object.entries(args)) s = s.split(`{${k}}`).join(String(v));
  return s;
}

export function detectLang(stored: string | null, navigatorLang: string | undefined): Lang {
  if (stored === 'en' || stored === 'zh') return stored;
  return navigatorLang?.toLowerCase().startsWith('zh') ? 'zh' : 'en';
}

/** Number formatting that does not depend on the UI language (decimal point always). */
export function fmt(v: number | null | undefined, decimals: number): string {
  return v === null || v === undefined || !Number.isFinite(v) ? '' : v.toFixed(decimals);
}

// ---------------------------------------------------------------- the core's messages
// Every message of the core crosses typed, `{code, params}` (rejected rows, failed cycles, run
// errors thrown by the wasm: crate/src/messages, crate/src/wasm/error.rs) and is rendered here by
// the core's one catalogue. A failure that is not the core's (a browser exception) has only its
// text: it is shown as it is, as data.

/** A typed core message in the UI language, from the core's one catalogue (crate/src/messages,
 * wasm `messageText`); before the core is loaded, its code. */
export function coreMessage(m: CoreMessage, lang: Lang = current): string {
  if (!coreLoaded()) return m.code;
  const c = core();
  // the hot module is built without its Chinese texts: they come with i18n-zh.ts (loadLang)
  if (lang === 'zh' && coreZh && coreZhGiven !== c) {
    c.setChineseTexts?.(coreZh.templates, coreZh.words);
    coreZhGiven = c;
  }
  return c.messageText(m.code, m.params ?? {}, lang);
}

/** Why something failed, in the UI language: the core's typed message through the catalogue;
 * a failure with only text (not from the core) as that text. */
export function failureText(f: Failure, lang: Lang = current): string {
  const m = messageOf(f);
  return m ? coreMessage(m, lang) : f.text;
}

/** A failed cycle's status: `error: <reason>` in the UI language (`reason`: the core's typed
 * reason; without one, e.g. a run saved by an older app, the status text as it is). */
export function errorStatus(status: string, reason: CoreMessage | null | undefined, lang: Lang = current): string {
  return reason ? t('status.errorReason', { reason: coreMessage(reason, lang) }, lang) : status;
}
