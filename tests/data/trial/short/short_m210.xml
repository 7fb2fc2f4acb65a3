<?xml version="1.0"?>
<!-- The short trial's M210: the south face's ground floor, then home and land. -->
<root BTCPP_format="4" main_tree_to_execute="ShortMission">
  <include path="../../../../scenarios/mbzirc2020_c3/missions/common.xml"/>
  <include path="../../../../scenarios/mbzirc2020_c3/missions/offered.xml"/>
  <BehaviorTree ID="ShortMission">
    <Sequence name="m210">
      <WaitForStart name="wait_for_clearance"/>
      <TakeOff height="2.5"/>
      <ForceSuccess>
        <SubTree ID="FacadeMission" name="south_facade" facade_path="-1,-1.9,2.5 | 5,-1.9,2.5" standoff="0;-2.5;0" facing="1.5708"
                 detection_time="90.0"/>
      </ForceSuccess>
      <SubTree ID="GotoAndLand" name="home" home="{home}"/>
    </Sequence>
  </BehaviorTree>
</root>
