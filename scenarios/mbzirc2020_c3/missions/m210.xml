<?xml version="1.0"?>
<!-- An M210 (water): the tower's east facade, then home and land. -->
<root BTCPP_format="4" main_tree_to_execute="M210Mission">
  <include path="common.xml"/>
  <!-- The re-tasking trees: this robot takes fires the station offers it. -->
  <include path="offered.xml"/>
  <BehaviorTree ID="M210Mission">
    <Sequence name="m210">
      <WaitForStart name="wait_for_clearance"/>
      <TakeOff height="4.0"/>
      <ForceSuccess>
        <SubTree ID="FacadeMission" name="east_facade"
                 facade_path="13.5,1,3.0 | 13.5,10,3.0 | 13.5,10,8.0 | 13.5,1,8.0 | 13.5,1,13.0 | 13.5,10,13.0" standoff="2.5;0;0" facing="3.14159"/>
      </ForceSuccess>
      <SubTree ID="GotoAndLand" name="home" home="{home}"/>
    </Sequence>
  </BehaviorTree>
</root>
