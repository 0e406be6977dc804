<?xml version="1.0" encoding="UTF-8"?>
<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:schemaLocation="http://www.landxml.org/schema/LandXML-1.2 http://www.landxml.org/schema/LandXML-1.2/LandXML-1.2.xsd" date="2025-09-16" time="07:45:00" version="1.2" language="English" readOnly="false">
  <Units>
    <Metric areaUnit="squareMeter" linearUnit="meter" volumeUnit="cubicMeter" temperatureUnit="celsius" pressureUnit="milliBars" diameterUnit="millimeter" angularUnit="decimal degrees" directionUnit="decimal degrees"/>
  </Units>
  <Project name="ShieldPose paper example"/>
  <Application name="ShieldPose example data" desc="design tunnel axis export" manufacturer="ShieldPose" version="1"/>
  <Alignments name="ShieldPose paper example">
    <Alignment name="PAPER-EXAMPLE-AXIS" length="65.0000000000" staStart="1000.0000000000" desc="Design tunnel axis of the paper example drive: line, arc R1600 left, grade +0.94 %">
      <CoordGeom name="PAPER-EXAMPLE-AXIS">
        <Line staStart="1000.0000000000" length="15.0000000000">
          <Start>28176.9890000000 23336.9990000000</Start>
          <End>28176.8633639428 23351.9984738435</End>
        </Line>
        <Curve rot="ccw" crvType="arc" staStart="1015.0000000000" length="50.0000000000" radius="1600.0000000000" chord="49.9979655196">
          <Start>28176.8633639428 23351.9984738435</Start>
          <Center>29776.8072405803 23365.3996532783</Center>
          <End>28177.2258042661 23401.9951256625</End>
          <PI>28176.6539534720 23376.9996315485</PI>
        </Curve>
      </CoordGeom>
      <Profile name="PAPER-EXAMPLE-AXIS">
        <ProfAlign name="PAPER-EXAMPLE-AXIS design grade">
          <PVI>1000.0000000000 -8.8230000000</PVI>
          <PVI>1065.0000000000 -8.2120000000</PVI>
        </ProfAlign>
      </Profile>
    </Alignment>
  </Alignments>
</LandXML>
