<?xml version="1.0"?>
<!-- The outage trial's second M210: the south face's first floor, then home and land. -->
<root BTCPP_format="4" main_tree_to_execute="OutageMission">
  <include path="../../../../scenarios/mbzirc2020_c3/missions/common.xml"/>
  <include path="../../../../scenarios/mbzirc2020_c3/missions/offered.xml"/>
  <BehaviorTree ID="OutageMission">
    <Sequence name="m210_2">
      <WaitForStart name="wait_for_clearance"/>
      <TakeOff height="7.5"/>
      <ForceSuccess>
        <SubTree ID="FacadeMission" name="south_facade_1" facade_path="5,-1.9,7.5 | 10,-1.9,7.5" standoff="0;-2.5;0" facing="1.5708"
                 detection_time="90.0"/>
      </ForceSuccess>
      <SubTree ID="GotoAndLand" name="home" home="{home}"/>
    </Sequence>
  </BehaviorTree>
</root>
