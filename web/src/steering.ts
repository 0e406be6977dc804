// Steering data as the core gives it (docs/steering.md): the wasm binding's typed rows, one per
// ring ahead, with the names of the steering CSV's columns (`null` where the CSV field is
// empty), and the ring table. Nothing here computes steering: the view only draws these numbers.

export interface SteeringRow {
  ahead_m: number;
  chainage_tail_m: number | null;
  hdev_tail_mm: number | null;
  vdev_tail_mm: number | null;
  chainage_head_m: number | null;
  hdev_head_mm: number | null;
  vdev_head_mm: number | null;
  sd_hdev_head_mm: number | null;
  sd_vdev_head_mm: number | null;
  rejoin_m: number | null;
  rejoin_rings: number | null;
  steer_h_mm_per_m: number | null;
  steer_v_mm_per_m: number | null;
  kappa_h_per_m: number | null;
  kappa_v_per_m: number | null;
  switch_h_m: number | null;
  switch_v_m: number | null;
  corr_hdev_head_mm: number | null;
  corr_vdev_head_mm: number | null;
  feasible: boolean | null;
  sd_hdev_tail_mm: number | null;
  sd_vdev_tail_mm: number | null;
  trend_kappa_h_per_m: number | null;
  trend_kappa_v_per_m: number | null;
  trend_hdev_head_mm: number | null;
  trend_vdev_head_mm: number | null;
  sd_trend_hdev_head_mm: number | null;
  sd_trend_vdev_head_mm: number | null;
}

export interface CycleSteering {
  cycle: string;
  rows: SteeringRow[];
}

/** A row of the ring table (the `--ring-table` columns). */
export interface RingRecord {
  ring: string;
  chainage_m: number | null;
  cycles: number;
  first_cycle: string | null;
  last_cycle: string | null;
  pitch_deg: number | null;
  roll_deg: number | null;
  yaw_deg: number | null;
  chainage_tail_m: number | null;
  hdev_tail_mm: number | null;
  vdev_tail_mm: number | null;
  chainage_head_m: number | null;
  hdev_head_mm: number | null;
  vdev_head_mm: number | null;
  alarms: number;
  prog_ahead_m: number | null;
  prog_hdev_head_mm: number | null;
  prog_vdev_head_mm: number | null;
  prog_sd_hdev_head_mm: number | null;
  rejoin_m: number | null;
  feasible: boolean | null;
}

/** The selected cycle's curves for the deviation plot: where the head is now, the prognosis
 * (straight ahead) and the correction curve (the head along the way back), per plane. */
export interface SteerCurve {
  cycle: string;
  /** the head now: chainage (m) and deviation (mm) */
  head: { chainage_m: number; dev_mm: { h: number; v: number | null } };
  /** per ring ahead: the predicted head (chainage, deviations) */
  prognosis: { chainage_m: number; h: number; v: number | null }[];
  /** per ring ahead: chainage (head + ahead along the axis) and the correction curve's
   * deviations */
  correction: { chainage_m: number; h: number | null; v: number | null }[];
}

/** The plot curves of a cycle's rows (no computation: the core's numbers, placed). */
export function steerCurve(cycle: string, head: { chainage_m: number; hdev_mm: number; vdev_mm: number | null }, rows: SteeringRow[]): SteerCurve {
  return {
    cycle,
    head: { chainage_m: head.chainage_m, dev_mm: { h: head.hdev_mm, v: head.vdev_mm } },
    prognosis: rows.flatMap((r) => (r.chainage_head_m !== null && r.hdev_head_mm !== null ? [{ chainage_m: r.chainage_head_m, h: r.hdev_head_mm, v: r.vdev_head_mm }] : [])),
    correction: rows.map((r) => ({ chainage_m: head.chainage_m + r.ahead_m, h: r.corr_hdev_head_mm, v: r.corr_vdev_head_mm })),
  };
}
