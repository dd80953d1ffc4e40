<!-- hilsim world: the case study's field for three vehicles at once — three
     pads of concentric rings (as in landing.xml) 30 m apart along the east
     axis, at east 0, 30 and 60 m (out of each other's cameras' view), and the same distractors near the first.
     MuJoCo MJCF, world frame ENU (x east, y north, z up), metres. The pad is
     one textured plane (pad_rings.png), visual only (contype/conaffinity 0):
     the ground carries a vehicle. -->
<mujoco model="landing_fleet">
  <visual>
    <global offwidth="1280" offheight="720"/>
    <quality shadowsize="1024" offsamples="0"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.4 0.4 0.4"/>
  </visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.9 0.95 1" width="256" height="256"/>
    <texture name="grass" type="2d" builtin="checker" rgb1="0.4 0.5 0.32" rgb2="0.43 0.53 0.35" width="512" height="512"/>
    <material name="grass" texture="grass" texrepeat="100 100"/>
    <material name="black" rgba="0.05 0.05 0.05 1" specular="0" shininess="0"/>
    <material name="white" rgba="0.95 0.95 0.95 1" specular="0" shininess="0"/>
    <material name="wood" rgba="0.6 0.45 0.25 1"/>
    <texture name="pad_rings" type="2d" file="pad_rings.png"/>
    <material name="pad_rings" texture="pad_rings" texrepeat="1 1" specular="0" shininess="0"/>
  </asset>
  <default>
    <default class="pad">
      <geom type="cylinder" contype="0" conaffinity="0"/>
    </default>
  </default>
  <worldbody>
    <light name="sun" directional="true" castshadow="true" pos="0 0 60" dir="-0.3 -0.2 -1" diffuse="0.7 0.7 0.7"/>
    <geom name="floor" type="plane" size="500 500 0.1" material="grass"/>
    <!-- the pads: 2 x 2 m planes 2 mm above the floor (MuJoCo x is east) -->
    <geom name="pad" type="plane" size="1 1 0.01" pos="0 0 0.002" material="pad_rings" contype="0" conaffinity="0"/>
    <geom name="pad_2" type="plane" size="1 1 0.01" pos="30 0 0.002" material="pad_rings" contype="0" conaffinity="0"/>
    <geom name="pad_3" type="plane" size="1 1 0.01" pos="60 0 0.002" material="pad_rings" contype="0" conaffinity="0"/>
    <!-- distractors -->
    <geom name="black_disc" class="pad" size="0.7 0.001" pos="-7 5 0.001" material="black"/>
    <geom name="white_mat" type="box" size="0.9 0.9 0.001" pos="6 -6 0.001" material="white" contype="0" conaffinity="0"/>
    <geom name="crate_1" type="box" pos="5 7 0.4" size="0.4 0.4 0.4" material="wood"/>
    <geom name="crate_2" type="box" pos="-5 -6 0.3" size="0.6 0.3 0.3" material="wood" euler="0 0 20"/>
  </worldbody>
</mujoco>
