<?xml version="1.0"?>
<LandXML version="1.2">
<Alignments>
<Alignment name="DEMO-TBM-AXIS" staStart="0">
<CoordGeom>
<Curve rot="ccw" radius="1" length="1e9"><Start>0 0</Start><Center>0 -1</Center></Curve>
</CoordGeom>

</Alignment>
</Alignments>
</LandXML>
