<?xml version="1.0"?>
<LandXML version="1.2">
<Alignments>
<Alignment name="DEMO-TBM-AXIS" staStart="0">
<CoordGeom>
<Line length="1"><Start>0 0</Start><End>1 0</End></Line>
<Spiral length="12.566370614" radiusStart="INF" radiusEnd="1" rot="cw" spiType="clothoid"/>
</CoordGeom>
<Profile><ProfAlign name="p"><PVI>0 0</PVI><PVI>5 1</PVI></ProfAlign></Profile>
</Alignment>
</Alignments>
</LandXML>
