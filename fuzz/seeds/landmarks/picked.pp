1<!DOCTYPE PickedPoints>
<PickedPoints>
 <DocumentData><DataFileName name="scan.ply"/></DocumentData>
 <point x="-3.2" y="3" z="9" active="1" name="pupil_right"/>
 <point name="pupil_left" x="3.2" y="3" z="9"/>
 < point x="1" y="1" z="1" active="0" name="off"/>
</PickedPoints>
