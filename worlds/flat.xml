<!-- hilsim world: an open field. MuJoCo MJCF, world frame ENU (x east,
     y north, z up), metres. hilsim adds the vehicles and the scenario's
     objects; see docs/world.md. -->
<mujoco model="flat">
  <visual>
    <global offwidth="1280" offheight="720"/>
    <quality shadowsize="1024" offsamples="0"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.4 0.4 0.4"/>
  </visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.9 0.95 1" width="256" height="256"/>
    <texture name="grass" type="2d" builtin="checker" rgb1="0.42 0.52 0.33" rgb2="0.45 0.55 0.36" width="512" height="512"/>
    <material name="grass" texture="grass" texrepeat="100 100"/>
  </asset>
  <worldbody>
    <light name="sun" directional="true" castshadow="true" pos="0 0 50" dir="-0.3 -0.2 -1" diffuse="0.7 0.7 0.7"/>
    <geom name="floor" type="plane" size="500 500 0.1" material="grass"/>
  </worldbody>
</mujoco>
