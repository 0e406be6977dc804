"""Writes spirals.xml, spirals_truth.csv and the malformed variants used by tests/design_axis.rs.

Independent of the Rust code: plan positions by composite Simpson integration of the heading,
vertical circle by intersecting the grade lines offset by R. X = north, Y = east, azimuth from +X
towards +Y, curvature positive to the right (rot="cw")."""
import math

STA0 = 1000.0
X0, Y0, AZ0 = 4500.25, 2300.75, math.radians(35.0)
# (tag, length, r_start, r_end, rot)   None radius = infinite
ELEMS = [
    ("Line", 30.0, None, None, None),
    ("Spiral", 40.0, None, 300.0, "cw"),
    ("Curve", 60.0, 300.0, 300.0, "cw"),
    ("Spiral", 40.0, 300.0, None, "cw"),
    ("Line", 20.0, None, None, None),
    ("Spiral", 30.0, None, 250.0, "ccw"),
    ("Curve", 50.0, 250.0, 250.0, "ccw"),
    ("Spiral", 30.0, 250.0, None, "ccw"),
    ("Line", 30.0, None, None, None),
]

def k_of(r, rot):
    if r is None:
        return 0.0
    return (1.0 if rot == "cw" else -1.0) / r

def integrate(x0, y0, az0, k0, k1, L, s, n=4000):
    """Position and azimuth at s along an element of linear curvature (Simpson, n even)."""
    c = (k1 - k0) / (2.0 * L)
    az = lambda u: az0 + k0 * u + c * u * u
    if s == 0.0:
        return x0, y0, az0
    h = s / n
    sx, sy = [], []
    for i in range(n + 1):
        w = 1 if i in (0, n) else (4 if i % 2 else 2)
        a = az(i * h)
        sx.append(w * math.cos(a))
        sy.append(w * math.sin(a))
    return x0 + math.fsum(sx) * h / 3, y0 + math.fsum(sy) * h / 3, az(s)

# Plan
elems = []
x, y, az, sta = X0, Y0, AZ0, STA0
for tag, L, r0, r1, rot in ELEMS:
    k0, k1 = k_of(r0, rot), k_of(r1, rot)
    elems.append((tag, L, r0, r1, rot, sta, x, y, az, k0, k1))
    x, y, az = integrate(x, y, az, k0, k1, L, L)
    sta += L
STA1 = sta

def plan_at(s):
    for (tag, L, r0, r1, rot, st, ex, ey, eaz, k0, k1) in elems:
        if s <= st + L + 1e-12:
            return integrate(ex, ey, eaz, k0, k1, L, s - st)
    raise ValueError(s)

# Profile: PVI, ParaCurve 80 m, CircCurve R 4000, PVI
PVIS = [(1000.0, 50.0), (1100.0, 51.2), (1220.0, 49.0), (1330.0, 49.9)]
PARA_L = 80.0
CIRC_R = 4000.0
g = [(PVIS[i + 1][1] - PVIS[i][1]) / (PVIS[i + 1][0] - PVIS[i][0]) for i in range(3)]
sp, zp = PVIS[2]
g1, g2 = g[1], g[2]
sag = g2 > g1
sgn = 1.0 if sag else -1.0
q1, q2 = math.sqrt(1 + g1 * g1), math.sqrt(1 + g2 * g2)
sc = sp + sgn * CIRC_R * (q2 - q1) / (g1 - g2)
zc = zp + g1 * (sc - sp) + sgn * CIRC_R * q1
def foot(gr):
    # foot of the centre on the line z = zp + gr (s - sp)
    t = ((sc - sp) + gr * (zc - zp)) / (1 + gr * gr)
    return sp + t
T1, T2 = foot(g1), foot(g2)
CIRC_LEN = T2 - T1

def elev(s):
    p0, p1, p2, p3 = PVIS
    b, e = p1[0] - PARA_L / 2, p1[0] + PARA_L / 2
    if b <= s <= e:
        u = s - b
        return p1[1] - g[0] * PARA_L / 2 + g[0] * u + (g[1] - g[0]) / (2 * PARA_L) * u * u
    if T1 <= s <= T2:
        return zc - sgn * math.sqrt(CIRC_R ** 2 - (s - sc) ** 2)
    for i in range(3):
        if s <= PVIS[i + 1][0]:
            return PVIS[i][1] + g[i] * (s - PVIS[i][0])
    raise ValueError(s)

def pt(x, y):
    return f"{x:.10f} {y:.10f}"

def radius(r):
    return "INF" if r is None else f"{r:.10f}"

lines = ['<?xml version="1.0" encoding="UTF-8"?>',
         '<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" version="1.2">',
         '  <Alignments name="test">',
         '    <Alignment name="OTHER" length="10" staStart="0">',
         '      <CoordGeom><Line><Start>0 0</Start><End>10 0</End></Line></CoordGeom>',
         '      <Profile><ProfAlign name="p"><PVI>0 0</PVI><PVI>10 1</PVI></ProfAlign></Profile>',
         '    </Alignment>',
         f'    <Alignment name="SPIRALS" length="{STA1 - STA0:.10f}" staStart="{STA0:.10f}">',
         '      <CoordGeom>']
for (tag, L, r0, r1, rot, st, ex, ey, eaz, k0, k1) in elems:
    x1, y1, _ = integrate(ex, ey, eaz, k0, k1, L, L)
    if tag == "Line":
        lines.append(f'        <Line staStart="{st:.10f}" length="{L:.10f}">')
    elif tag == "Curve":
        lines.append(f'        <Curve rot="{rot}" crvType="arc" staStart="{st:.10f}" length="{L:.10f}" radius="{r0:.10f}">')
    else:
        lines.append(f'        <Spiral staStart="{st:.10f}" length="{L:.10f}" radiusStart="{radius(r0)}" radiusEnd="{radius(r1)}" rot="{rot}" spiType="clothoid">')
    lines.append(f'          <Start>{pt(ex, ey)}</Start>')
    if tag == "Curve":
        sgn_r = 1.0 if rot == "cw" else -1.0
        cx, cy = ex - sgn_r * r0 * math.sin(eaz), ey + sgn_r * r0 * math.cos(eaz)
        lines.append(f'          <Center>{pt(cx, cy)}</Center>')
    lines.append(f'          <End>{pt(x1, y1)}</End>')
    lines.append(f'        </{tag}>')
lines += ['      </CoordGeom>',
          '      <Profile name="SPIRALS">',
          '        <ProfAlign name="SPIRALS grade">',
          f'          <PVI>{PVIS[0][0]:.10f} {PVIS[0][1]:.10f}</PVI>',
          f'          <ParaCurve length="{PARA_L:.10f}">{PVIS[1][0]:.10f} {PVIS[1][1]:.10f}</ParaCurve>',
          f'          <CircCurve length="{CIRC_LEN:.10f}" radius="-{CIRC_R:.10f}">{PVIS[2][0]:.10f} {PVIS[2][1]:.10f}</CircCurve>',
          f'          <PVI>{PVIS[3][0]:.10f} {PVIS[3][1]:.10f}</PVI>',
          '        </ProfAlign>',
          '      </Profile>',
          '    </Alignment>',
          '  </Alignments>',
          '</LandXML>']
xml = "\n".join(lines) + "\n"
open("spirals.xml", "w").write(xml)

with open("spirals_truth.csv", "w") as f:
    f.write("station,x,y,z,azimuth_rad\n")
    s = STA0
    while s <= STA1 + 1e-9:
        x, y, a = plan_at(s)
        f.write(f"{s:.6f},{x:.12f},{y:.12f},{elev(s):.12f},{a % (2 * math.pi):.15f}\n")
        s += 2.5

def variant(name, old, new):
    assert old in xml, old
    open(name, "w").write(xml.replace(old, new, 1))

variant("bad_number.xml", 'length="60.0000000000" radius="300', 'length="6O.0" radius="300')
variant("missing_profile.xml", '      <Profile name="SPIRALS">', '      <NoProfile name="SPIRALS">')
variant("missing_profile.xml", '      <Profile name="SPIRALS">', '      <Profile name="SPIRALS"><!-- no ProfAlign --></Profile>\n      <Unused name="SPIRALS">')
xml2 = open("missing_profile.xml").read().replace('      </Profile>\n    </Alignment>\n  </Alignments>', '      </Unused>\n    </Alignment>\n  </Alignments>')
open("missing_profile.xml", "w").write(xml2)
variant("sta_equation.xml", '      <CoordGeom>\n        <Line staStart="1000', '      <StaEquation staAhead="1100" staBack="1000"/>\n      <CoordGeom>\n        <Line staStart="1000')
e = elems[4]
x1, y1, _ = integrate(*e[6:9], e[9], e[10], e[1], e[1])
variant("gap.xml", f'<End>{pt(x1, y1)}</End>', f'<End>{pt(x1 + 0.003, y1)}</End>')
print("length", STA1 - STA0, "circ", CIRC_LEN, T1, T2)
