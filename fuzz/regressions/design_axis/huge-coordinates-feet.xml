<?xml version="1.0"?>
<LandXML version="1.2"><Units><Imperial linearUnit="USSurveyFoot"/></Units>
<Alignments>
<Alignment name="DEMO-TBM-AXIS" staStart="0">
<CoordGeom>
<Line><Start>1e15 1e15</Start><End>1e15 2e15</End></Line>
<Curve rot="cw" radius="1.5"><Start>1e15 2e15</Start><Center>1e15 2e15</Center><End>1e15 2e15</End></Curve>
</CoordGeom>

</Alignment>
</Alignments>
</LandXML>
