<?xml version="1.0"?>
<!-- A disc-shaped body moving in the plane z = 0.5 on two prismatic joints (x, y in [0, 10] m):
     the smallest robot on which connection-planner behaviour can be seen and checked. -->
<robot name="planar_point">
  <link name="base"/>
  <link name="carriage"/>
  <link name="body">
    <collision><geometry><sphere radius="0.1"/></geometry></collision>
  </link>
  <joint name="x" type="prismatic">
    <parent link="base"/><child link="carriage"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="10" effort="1" velocity="1"/>
  </joint>
  <joint name="y" type="prismatic">
    <parent link="carriage"/><child link="body"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="10" effort="1" velocity="1"/>
  </joint>
</robot>
