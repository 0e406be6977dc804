<?xml version="1.0"?>
<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:schemaLocation="http://www.landxml.org/schema/LandXML-1.2 http://www.landxml.org/schema/LandXML-1.2/LandXML-1.2.xsd" date="2020-04-18" time="10:05:36" version="1.2" language="English" readOnly="false">
	<Units>
		<Metric areaUnit="squareMeter" linearUnit="meter" volumeUnit="cubicMeter" temperatureUnit="celsius" pressureUnit="milliBars" diameterUnit="millimeter" angularUnit="decimal degrees" directionUnit="decimal degrees"></Metric>
	</Units>
	<Project name="C:\Users\Hakan\AppData\Local\Temp\Drawing1_1_5419_6c5c0b43.sv$"></Project>
	<Application name="Autodesk Civil 3D" desc="Civil 3D" manufacturer="Autodesk, Inc." version="2020" manufacturerURL="www.autodesk.com/civil" timeStamp="2020-04-18T10:05:36"></Application>
	<Alignments name="">
		<Alignment name="K1 A Kolu" length="427.237184837352" staStart="0." desc="">
			<CoordGeom>
				<Line dir="67.251109381296" length="0.000819771453">
					<Start>4274070.753173000179 508037.628257000004</Start>
					<End>4274070.753929000348 508037.628573999973</End>
				</Line>
				<Spiral length="70." radiusEnd="280." radiusStart="INF" rot="cw" spiType="clothoid" theta="7.161972439135" totalY="2.91341307625" totalX="69.890704091124" tanLong="46.704918331323" tanShort="23.368111542276">
					<Start>4274070.753929000348 508037.628573999973</Start>
					<PI>4274113.831784103066 508055.674288070935</PI>
					<End>4274134.091305663809 508067.319906263554</End>
				</Spiral>
				<Curve rot="cw" chord="151.330163538101" crvType="arc" delta="31.356197101037" dirEnd="28.752567288982" dirStart="60.108764390019" external="10.819922114418" length="153.235286437308" midOrd="10.41736814305" radius="279.999999905782" tangent="78.588975668328">
					<Start>4274134.091305663809 508067.319906263554</Start>
					<Center>4273994.551870171912 508310.072343717271</Center>
					<End>4274240.029326887801 508175.384489063057</End>
					<PI>4274202.225824974477 508106.485125207575</PI>
				</Curve>
				<Spiral length="89.9999108" radiusEnd="INF" radiusStart="280." rot="cw" spiType="clothoid" theta="9.208241152489" totalY="4.812531137179" totalX="89.76772756509" tanLong="60.081318646017" tanShort="30.073964328913">
					<Start>4274240.029329000041 508175.384482999973</Start>
					<PI>4274254.495749112219 508201.750484203338</PI>
					<End>4274274.595113612711 508258.370095621911</End>
				</Spiral>
				<Spiral length="89.9993965" radiusEnd="95." radiusStart="INF" rot="ccw" spiType="clothoid" theta="27.139924095655" totalY="13.984210582153" totalX="88.000914605039" tanLong="60.720262809959" tanShort="30.656028900861">
					<Start>4274274.595096999779 508258.370048000012</Start>
					<PI>4274294.908211830072 508315.591789336817</PI>
					<End>4274317.213054243475 508336.622388778429</End>
				</Spiral>
				<Curve rot="ccw" chord="23.937839322629" crvType="arc" delta="14.475702752783" dirEnd="61.159952662112" dirStart="46.684249909329" external="0.763070233487" length="24.001624080244" midOrd="0.7569898501" radius="94.999999982258" tangent="12.065057833128">
					<Start>4274317.213054243475 508336.622388778429</Start>
					<Center>4274382.384800820611 508267.501889324805</Center>
					<End>4274336.560025333427 508350.719014654576</End>
					<PI>4274325.991399753839 508344.899240269791</PI>
				</Curve>
				<Line dir="61.172206545055" length="0.000147248347">
					<Start>4274336.560026999563 508350.719014999981</Start>
					<End>4274336.560155999847 508350.719085999997</End>
				</Line>
			</CoordGeom>
		</Alignment>
	</Alignments>
</LandXML>