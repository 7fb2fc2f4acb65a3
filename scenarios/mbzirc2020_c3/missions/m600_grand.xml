<?xml version="1.0"?>
<!-- The M600 in the Grand Challenge: no blanket fires, so the paper's mission without its outdoor
     part: the annex's west facade (ground floor) with water, then home and land. The attack
     point is 0.3 m above the fire: the front camera looks 10 degrees down, and at the fire's own
     height 2.5 m off the fire sits at the image's top edge (seed 1 saw nothing there). -->
<root BTCPP_format="4" main_tree_to_execute="M600GrandMission">
  <include path="common.xml"/>
  <!-- The re-tasking trees: this robot takes fires the station offers it. -->
  <include path="offered.xml"/>
  <BehaviorTree ID="M600GrandMission">
    <Sequence name="m600">
      <WaitForStart name="wait_for_clearance"/>
      <TakeOff height="4.0"/>
      <ForceSuccess>
        <SubTree ID="FacadeMission" name="annex_west_facade"
                 facade_path="-13.0,2,2.5 | -13.0,13,2.5 | -13.0,13,5.0 | -13.0,2,5.0" standoff="-2.5;0;0.3" facing="0.0"/>
      </ForceSuccess>
      <SubTree ID="GotoAndLand" name="home" home="{home}"/>
    </Sequence>
  </BehaviorTree>
</root>
