<?xml version="1.0" encoding="UTF-8"?>
<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" version="1.2">
  <Alignments name="test">
    <Alignment name="OTHER" length="10" staStart="0">
      <CoordGeom><Line><Start>0 0</Start><End>10 0</End></Line></CoordGeom>
      <Profile><ProfAlign name="p"><PVI>0 0</PVI><PVI>10 1</PVI></ProfAlign></Profile>
    </Alignment>
    <Alignment name="SPIRALS" length="330.0000000000" staStart="1000.0000000000">
      <CoordGeom>
        <Line staStart="1000.0000000000" length="30.0000000000">
          <Start>4500.2500000000 2300.7500000000</Start>
          <End>4524.8245613287 2317.9572930905</End>
        </Line>
        <Spiral staStart="1030.0000000000" length="40.0000000000" radiusStart="INF" radiusEnd="300.0000000000" rot="cw" spiType="clothoid">
          <Start>4524.8245613287 2317.9572930905</Start>
          <End>4557.0663995050 2341.6180597572</End>
        </Spiral>
        <Curve rot="cw" crvType="arc" staStart="1070.0000000000" length="60.0000000000" radius="300.0000000000">
          <Start>4557.0663995050 2341.6180597572</Start>
          <Center>4369.0048032914 2575.3547407244</Center>
          <End>4599.7539983059 2383.6393031609</End>
        </Curve>
        <Spiral staStart="1130.0000000000" length="40.0000000000" radiusStart="300.0000000000" radiusEnd="INF" rot="cw" spiType="clothoid">
          <Start>4599.7539983059 2383.6393031609</Start>
          <End>4623.9190612147 2415.5049232374</End>
        </Spiral>
        <Line staStart="1170.0000000000" length="20.0000000000">
          <Start>4623.9190612147 2415.5049232374</Start>
          <End>4635.6469061379 2431.7054680881</End>
        </Line>
        <Spiral staStart="1190.0000000000" length="30.0000000000" radiusStart="INF" radiusEnd="250.0000000000" rot="ccw" spiType="clothoid">
          <Start>4635.6469061379 2431.7054680881</Start>
          <End>4653.7182329260 2455.6457936417</End>
        </Spiral>
        <Curve rot="ccw" crvType="arc" staStart="1220.0000000000" length="50.0000000000" radius="250.0000000000">
          <Start>4653.7182329260 2455.6457936417</Start>
          <Center>4847.0700335287 2297.1684097547</Center>
          <End>4689.0569917955 2490.8998698798</End>
        </Curve>
        <Spiral staStart="1270.0000000000" length="30.0000000000" radiusStart="250.0000000000" radiusEnd="INF" rot="ccw" spiType="clothoid">
          <Start>4689.0569917955 2490.8998698798</Start>
          <End>4713.0406048396 2508.9137074734</End>
        </Spiral>
        <Line staStart="1300.0000000000" length="30.0000000000">
          <Start>4713.0406048396 2508.9137074734</Start>
          <End>4737.3835580185 2526.4471221588</End>
        </Line>
      </CoordGeom>
      <Profile name="SPIRALS">
        <ProfAlign name="SPIRALS grade">
          <PVI>1000.0000000000 50.0000000000</PVI>
          <ParaCurve length="80.0000000000">1100.0000000000 51.2000000000</ParaCurve>
          <CircCurve length="106.0471897304" radius="-4000.0000000000">1220.0000000000 49.0000000000</CircCurve>
          <PVI>1330.0000000000 49.9000000000</PVI>
        </ProfAlign>
      </Profile>
    </Alignment>
  </Alignments>
</LandXML>
