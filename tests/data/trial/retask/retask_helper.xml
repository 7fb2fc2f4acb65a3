<?xml version="1.0"?>
<!-- The re-tasking trial's helper: up to its own band, over to the tower's south-east corner and
     a wait there (its own mission, which the award suspends and which resumes after it), home. -->
<root BTCPP_format="4" main_tree_to_execute="HelperMission">
  <include path="../../../../scenarios/mbzirc2020_c3/missions/common.xml"/>
  <include path="../../../../scenarios/mbzirc2020_c3/missions/offered.xml"/>
  <BehaviorTree ID="HelperMission">
    <Sequence name="m210_2">
      <WaitForStart name="wait_for_clearance"/>
      <TakeOff height="7.5"/>
      <GoToGoal name="station_point" waypoint="12;-7;7.5"/>
      <Wait name="stand_by" seconds="30"/>
      <SubTree ID="GotoAndLand" name="home" home="{home}"/>
    </Sequence>
  </BehaviorTree>
</root>
