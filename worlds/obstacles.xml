<!-- hilsim world: obstacles around an open square. MuJoCo MJCF, world frame
     ENU (x east, y north, z up), metres: pos="east north up", box sizes are
     half-extents. The square within 12 m of the origin is free up to 20 m;
     a mission that stays in it at 10 m touches nothing. See docs/world.md. -->
<mujoco model="obstacles">
  <visual>
    <global offwidth="1280" offheight="720"/>
    <quality shadowsize="1024" offsamples="0"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.4 0.4 0.4"/>
  </visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.9 0.95 1" width="256" height="256"/>
    <texture name="ground" type="2d" builtin="checker" rgb1="0.5 0.5 0.48" rgb2="0.55 0.55 0.52" width="512" height="512"/>
    <material name="ground" texture="ground" texrepeat="100 100"/>
    <material name="concrete" rgba="0.7 0.7 0.68 1"/>
    <material name="brick" rgba="0.62 0.3 0.22 1"/>
    <material name="wood" rgba="0.6 0.45 0.25 1"/>
    <material name="steel" rgba="0.35 0.37 0.4 1"/>
  </asset>
  <worldbody>
    <light name="sun" directional="true" castshadow="true" pos="0 0 60" dir="-0.3 -0.2 -1" diffuse="0.7 0.7 0.7"/>
    <geom name="floor" type="plane" size="500 500 0.1" material="ground"/>
    <!-- a wall across the north side: 20 m wide, 6 m high, 0.4 m thick, 25 m north -->
    <geom name="wall_north" type="box" pos="0 25 3" size="10 0.2 3" material="brick"/>
    <!-- a wall to the east, 20 m out, 4 m high -->
    <geom name="wall_east" type="box" pos="20 0 2" size="0.2 8 2" material="brick"/>
    <!-- a building to the west: 12 x 16 m, 15 m high -->
    <geom name="building" type="box" pos="-22 5 7.5" size="6 8 7.5" material="concrete"/>
    <geom name="building_roof" type="box" pos="-22 5 15.2" size="6.2 8.2 0.2" material="steel"/>
    <!-- poles along the south edge -->
    <geom name="pole_1" type="cylinder" pos="-6 -15 4" size="0.15 4" material="steel"/>
    <geom name="pole_2" type="cylinder" pos="0 -15 4" size="0.15 4" material="steel"/>
    <geom name="pole_3" type="cylinder" pos="6 -15 4" size="0.15 4" material="steel"/>
    <!-- crates: one stacked on another -->
    <geom name="crate_1" type="box" pos="14 14 0.5" size="0.5 0.5 0.5" material="wood"/>
    <geom name="crate_2" type="box" pos="14 14 1.5" size="0.5 0.5 0.5" material="wood" euler="0 0 30"/>
    <!-- a platform to land on: 3 x 3 m, 1.5 m high, south-east -->
    <geom name="platform" type="box" pos="15 -8 0.75" size="1.5 1.5 0.75" material="concrete"/>
  </worldbody>
</mujoco>
