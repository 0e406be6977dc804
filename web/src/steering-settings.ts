// The project's `steering` keys (formats.md 1.1 "Project file", docs/steering.md) in the project
// form: ring length, rings ahead, and the two steering limits. An empty field removes the key
// (the core's default: 1.5 m, 5 rings, no limit); the core checks the ranges when the project is
// solved and names the key (`steering.ring_length_m: …`).
import { h } from './dom';
import { t } from './i18n';
import type { Project, SteeringKeys } from './project';

type NumInput = (id: string, label: string, value: number, set: (v: number) => void, help?: string) => HTMLElement;

export function steeringFieldset(p: Project, numInput: NumInput): HTMLElement {
  const get = (k: keyof SteeringKeys) => p.steering?.[k] ?? NaN;
  const set = (k: keyof SteeringKeys) => (v: number) => {
    const st: SteeringKeys = { ...(p.steering ?? {}) };
    if (Number.isNaN(v)) delete st[k];
    else st[k] = v;
    if (Object.keys(st).length) p.steering = st;
    else delete p.steering;
  };
  return h('fieldset', { class: 'steering-settings' }, h('legend', {}, t('project.steering')),
    h('div', { class: 'grid4' },
      numInput('steering.ring_length_m', t('project.ringLength'), get('ring_length_m'), set('ring_length_m'), t('project.help.ringLength')),
      numInput('steering.ahead_rings', t('project.aheadRings'), get('ahead_rings'), set('ahead_rings'), t('project.help.aheadRings')),
      numInput('steering.min_radius_m', t('project.minRadius'), get('min_radius_m'), set('min_radius_m'), t('project.help.minRadius')),
      numInput('steering.max_mm_per_m', t('project.maxMmPerM'), get('max_mm_per_m'), set('max_mm_per_m'), t('project.help.maxMmPerM'))));
}
