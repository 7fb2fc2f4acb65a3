<?xml version="1.0"?>
<!-- SIAR (the UGV): enter the building through the annex entrance, then inspect two points with
     CheckFireAndExtinguish; the second runs whatever the first found. -->
<root BTCPP_format="4" main_tree_to_execute="SiarMission">
  <include path="common.xml"/>
  <BehaviorTree ID="SiarMission">
    <Sequence name="siar">
      <WaitForStart name="wait_for_start"/>
      <Sequence name="enter_building">
        <GoToGoal name="before_entrance" waypoint="-8.3;-1.5;0" tolerance="0.4"/>
        <GoToGoal name="through_entrance" waypoint="-8.3;2.0;0" tolerance="0.4"/>
      </Sequence>
      <ForceSuccess>
        <SubTree ID="CheckFireAndExtinguish" name="west_room" point="-8.0;3.5;0"/>
      </ForceSuccess>
      <ForceSuccess>
        <SubTree ID="CheckFireAndExtinguish" name="east_room" point="-3.0;7.0;0"/>
      </ForceSuccess>
    </Sequence>
  </BehaviorTree>
</root>
