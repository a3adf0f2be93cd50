<!--
  realgap arm scene (task `arm`): the Panda-class arm of panda_door.xml alone, for free-motion
  logs without contact. Kinematics: the manufacturer's (Craig) DH parameters; inertial
  parameters: Gaz et al., IEEE RA-L 2019 (as in franka_ros), the hand included, fingers rigid.
  Nothing else: no joint damping, armature or friction (those are catalogue effects), no
  collisions.
  The position gains are those of the reality stand-in's excitation controller (about 8 Hz
  closed-loop bandwidth per joint), soft enough for explicit Euler at 1 ms. Explicit Euler
  (no implicit damping) makes the simulated torque sensor agree with continuous-time inverse
  dynamics: an implicit integrator's correction h*(kv + damping)*qacc would show up as a model
  error, and RK4 under a piecewise-constant command measures torques that differ from the
  step's mean.
-->
<mujoco model="panda_arm">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.00025" integrator="Euler">
    <flag eulerdamp="disable"/>
  </option>

  <default>
    <default class="panda">
      <joint armature="0" damping="0" solreffriction="0.0005 1"/>
      <geom type="capsule" contype="0" conaffinity="0" group="1" rgba="0.95 0.95 0.95 1" mass="0"/>
      <position ctrlrange="-3 3" forcerange="-87 87"/>
      <default class="wrist">
        <position forcerange="-87 87"/>
      </default>
    </default>
  </default>

  <worldbody>
    <light pos="0 0 2.5" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="2 2 0.05" rgba="0.8 0.8 0.8 1" contype="0" conaffinity="0"/>

    <body name="link0" childclass="panda">
      <inertial mass="0.629769" pos="-0.041018 -0.00014 0.049974"
                fullinertia="0.00315 0.00388 0.004285 8.2904e-07 0.00015 8.2299e-06"/>
      <geom fromto="0 0 0 0 0 0.3" size="0.06"/>
      <body name="link1" pos="0 0 0.333">
        <inertial mass="4.970684" pos="0.003875 0.002081 -0.04762"
                  fullinertia="0.70337 0.70661 0.009117 -0.000139 0.006772 0.019169"/>
        <joint name="joint1" range="-2.8973 2.8973"/>
        <geom fromto="0 0 -0.15 0 0 0.06" size="0.06"/>
        <body name="link2" quat="1 -1 0 0">
          <inertial mass="0.646926" pos="-0.003141 -0.02872 0.003495"
                    fullinertia="0.007962 0.02811 0.025995 -0.003925 0.010254 0.000704"/>
          <joint name="joint2" range="-1.7628 1.7628"/>
          <geom fromto="0 0 -0.06 0 -0.2 0" size="0.06"/>
          <body name="link3" pos="0 -0.316 0" quat="1 1 0 0">
            <inertial mass="3.228604" pos="0.027518 0.039252 -0.066502"
                      fullinertia="0.037242 0.036155 0.01083 -0.004761 -0.011396 -0.012805"/>
            <joint name="joint3" range="-2.8973 2.8973"/>
            <geom fromto="0 0 -0.1 0.0825 0 0" size="0.055"/>
            <body name="link4" pos="0.0825 0 0" quat="1 1 0 0">
              <inertial mass="3.587895" pos="-0.05317 0.104419 0.027454"
                        fullinertia="0.025853 0.019552 0.028323 0.007796 -0.001332 0.008641"/>
              <joint name="joint4" range="-3.0718 -0.0698"/>
              <geom fromto="0 0 0 -0.0825 0.2 0" size="0.055"/>
              <body name="link5" pos="-0.0825 0.384 0" quat="1 -1 0 0">
                <inertial mass="1.225946" pos="-0.011953 0.041065 -0.038437"
                          fullinertia="0.035549 0.029474 0.008627 -0.002117 -0.004037 0.000229"/>
                <joint name="joint5" range="-2.8973 2.8973"/>
                <geom fromto="0 0 -0.22 0 0.08 -0.05" size="0.05"/>
                <body name="link6" quat="1 1 0 0">
                  <inertial mass="1.666555" pos="0.060149 -0.014117 -0.010517"
                            fullinertia="0.001964 0.004354 0.005433 0.000109 -0.001158 0.000341"/>
                  <joint name="joint6" range="-0.0175 3.7525"/>
                  <geom fromto="0 0 -0.04 0.088 0 0" size="0.045"/>
                  <body name="link7" pos="0.088 0 0" quat="1 1 0 0">
                    <inertial mass="0.735522" pos="0.010517 -0.004252 0.061597"
                              fullinertia="0.012516 0.010027 0.004815 -0.000428 -0.001196 -0.000741"/>
                    <joint name="joint7" range="-2.8973 2.8973"/>
                    <geom fromto="0 0 -0.02 0 0 0.09" size="0.04"/>
                    <body name="hand" pos="0 0 0.107" quat="0.9238795 0 0 -0.3826834">
                      <inertial mass="0.73" pos="-0.01 0 0.03" diaginertia="0.001 0.0025 0.0017"/>
                      <geom type="box" size="0.02 0.1 0.03" pos="0 0 0.03"/>
                      <!-- carries the `payload` effect: a point mass on the hand, ~0 unless set -->
                      <body name="payload" pos="0 0 0.06">
                        <inertial mass="1e-6" pos="0 0 0" diaginertia="1e-12 1e-12 1e-12"/>
                      </body>
                      <body name="left_finger" pos="0 0 0.0584">
                        <inertial mass="0.015" pos="0 0 0.02" diaginertia="2.375e-06 2.375e-06 7.5e-07"/>
                        <geom type="box" size="0.01 0.004 0.027" pos="0 0.008 0.027"/>
                      </body>
                      <body name="right_finger" pos="0 0 0.0584" quat="0 0 0 1">
                        <inertial mass="0.015" pos="0 0 0.02" diaginertia="2.375e-06 2.375e-06 7.5e-07"/>
                        <geom type="box" size="0.01 0.004 0.027" pos="0 0.008 0.027"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="act1" class="panda" joint="joint1" kp="6000" kv="90" ctrlrange="-2.8973 2.8973"/>
    <position name="act2" class="panda" joint="joint2" kp="20000" kv="300" ctrlrange="-1.7628 1.7628"/>
    <position name="act3" class="panda" joint="joint3" kp="10000" kv="150" ctrlrange="-2.8973 2.8973"/>
    <position name="act4" class="panda" joint="joint4" kp="10000" kv="150" ctrlrange="-3.0718 -0.0698"/>
    <position name="act5" class="wrist" joint="joint5" kp="500" kv="7.5" ctrlrange="-2.8973 2.8973"/>
    <position name="act6" class="wrist" joint="joint6" kp="550" kv="8" ctrlrange="-0.0175 3.7525"/>
    <position name="act7" class="wrist" joint="joint7" kp="70" kv="1" ctrlrange="-2.8973 2.8973"/>
  </actuator>

  <sensor>
    <jointactuatorfrc name="tau1" joint="joint1"/>
    <jointactuatorfrc name="tau2" joint="joint2"/>
    <jointactuatorfrc name="tau3" joint="joint3"/>
    <jointactuatorfrc name="tau4" joint="joint4"/>
    <jointactuatorfrc name="tau5" joint="joint5"/>
    <jointactuatorfrc name="tau6" joint="joint6"/>
    <jointactuatorfrc name="tau7" joint="joint7"/>
    <jointpos name="q1" joint="joint1"/>
    <jointpos name="q2" joint="joint2"/>
    <jointpos name="q3" joint="joint3"/>
    <jointpos name="q4" joint="joint4"/>
    <jointpos name="q5" joint="joint5"/>
    <jointpos name="q6" joint="joint6"/>
    <jointpos name="q7" joint="joint7"/>
    <jointvel name="dq1" joint="joint1"/>
    <jointvel name="dq2" joint="joint2"/>
    <jointvel name="dq3" joint="joint3"/>
    <jointvel name="dq4" joint="joint4"/>
    <jointvel name="dq5" joint="joint5"/>
    <jointvel name="dq6" joint="joint6"/>
    <jointvel name="dq7" joint="joint7"/>
  </sensor>
</mujoco>
