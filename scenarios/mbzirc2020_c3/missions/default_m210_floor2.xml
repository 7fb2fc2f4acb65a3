<?xml version="1.0"?>
<!-- The default trial's first M210 (water): the tower's second floor, indoors (24 points, the
     highest weight), entered through the south UAV window (x 3.9..5.9, z 11..13); then out the
     same way, home and land. -->
<root BTCPP_format="4" main_tree_to_execute="M210Floor2Mission">
  <!-- No re-tasking trees: its litre is for the indoor fire (16 or 24 points), not an offered
       facade (8 or 14), so it refuses offers ("no tree ... in the mission file"). -->
  <include path="default_common.xml"/>
  <BehaviorTree ID="M210Floor2Mission">
    <Sequence name="m210_floor2">
      <WaitForStart name="wait_for_clearance"/>
      <TakeOff height="4.0"/>
      <!-- Any failure on the way in or inside still leaves the room and goes home. -->
      <ForceSuccess>
        <Sequence name="floor_2_indoors">
          <SubTree ID="EnterThroughWindow" name="into_floor_2" outside="4.9;-2.0;11.4" inside="4.9;2.6;11.4" facing_in="1.5708"/>
          <ForceSuccess>
            <SubTree ID="TowerFloor2IndoorMission" name="floor_2"/>
          </ForceSuccess>
          <SubTree ID="LeaveThroughWindow" name="out_of_floor_2" inside="4.9;2.6;11.5" outside="4.9;-2.0;11.4" facing_out="-1.5708"/>
        </Sequence>
      </ForceSuccess>
      <SubTree ID="GotoAndLand" name="home" home="{home}"/>
    </Sequence>
  </BehaviorTree>
</root>
