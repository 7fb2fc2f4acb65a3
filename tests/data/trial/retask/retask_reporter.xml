<?xml version="1.0"?>
<!-- The re-tasking trial's reporter: past the south face's fire facing it, with no detection
     task (its perception still confirms the fire and reports it unclaimed), then home. -->
<root BTCPP_format="4" main_tree_to_execute="ReporterMission">
  <BehaviorTree ID="ReporterMission">
    <Sequence name="m210_1">
      <WaitForStart name="wait_for_clearance"/>
      <TakeOff height="2.5"/>
      <FollowPath waypoints="-1,-3.2,2.5 | 5,-3.2,2.5" yaw="1.5708" speed="0.6"/>
      <GoToGoal waypoint="{home}" tolerance="0.5"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
