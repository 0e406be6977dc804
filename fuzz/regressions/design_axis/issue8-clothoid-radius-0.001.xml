<?xml version="1.0"?>
<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" version="1.2">
<Alignments>
<Alignment name="DEMO-TBM-AXIS" length="101" staStart="0">
<CoordGeom>
<Line staStart="0" length="1"><Start>0 0</Start><End>1 0</End></Line>
<Spiral staStart="1" length="100" radiusStart="INF" radiusEnd="0.001" rot="cw" spiType="clothoid"/>
</CoordGeom>
<Profile><ProfAlign name="p"><PVI>0 0</PVI><PVI>101 1</PVI></ProfAlign></Profile>
</Alignment>
</Alignments>
</LandXML>
