<?xml version="1.0"?>
<!-- The default trial's second M210 (water): the tower's first floor, indoors (16 points),
     entered through the north UAV window (x 2.5..4.5, z 6..8): the other M210 takes the south
     window to the floor above, and the station holds UAVs closer than 5 m, slabs or not; then
     out the same way, home and land. -->
<root BTCPP_format="4" main_tree_to_execute="M210Floor1Mission">
  <!-- No re-tasking trees: its litre is for the indoor fire (16 or 24 points), not an offered
       facade (8 or 14), so it refuses offers ("no tree ... in the mission file"). -->
  <include path="default_common.xml"/>
  <BehaviorTree ID="M210Floor1Mission">
    <Sequence name="m210_floor1">
      <WaitForStart name="wait_for_clearance"/>
      <TakeOff height="4.0"/>
      <!-- Any failure on the way in or inside still leaves the room and goes home. -->
      <ForceSuccess>
        <Sequence name="floor_1_indoors">
          <!-- Round the tower's west side, 2.8 m off it and 3 m over the annex roof: the planner's
               own way passed slab_1's rim (seeds 14, 18). -->
          <FollowPath name="round_the_tower" waypoints="-3.0,-3.0,6.4 | -3.0,13.0,6.4"/>
          <SubTree ID="EnterThroughWindow" name="into_floor_1" outside="3.5;13.0;6.4" inside="3.5;8.0;6.6" facing_in="-1.5708"/>
          <ForceSuccess>
            <SubTree ID="TowerFloor1IndoorMission" name="floor_1"/>
          </ForceSuccess>
          <SubTree ID="LeaveThroughWindow" name="out_of_floor_1" inside="3.5;8.0;6.6" outside="3.5;13.0;6.4" facing_out="1.5708"/>
        </Sequence>
      </ForceSuccess>
      <ForceSuccess>
        <FollowPath name="back_round_the_tower" waypoints="-3.0,13.0,6.4 | -3.0,-3.0,6.4"/>
      </ForceSuccess>
      <SubTree ID="GotoAndLand" name="home" home="{home}"/>
    </Sequence>
  </BehaviorTree>
</root>
