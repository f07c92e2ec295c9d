<?xml version="1.0"?>
<!--
  Franka Emika Panda, 7 revolute joints, no hand: the arm up to its flange,
  with a fixed frame panda_tool at the flange. Written for selfmotion.

  Sources of every number in this file:

  [K] Kinematics: Franka Control Interface documentation, "Robot and interface
      specifications", section "Denavit-Hartenberg parameters" (Craig's
      convention), frankaemika/docs control_parameters.html (commit
      4672efa2d41557f15369340f0277c6787b8af6ea); the same table is
      matlab/utils/Load_Franka_DH.m of marcocognetti/FrankaEmikaPandaDynModel:

          row      a (m)     d (m)    alpha (rad)
          Joint 1  0         0.333    0
          Joint 2  0         0        -pi/2
          Joint 3  0         0.316    pi/2
          Joint 4  0.0825    0        pi/2
          Joint 5  -0.0825   0.384    -pi/2
          Joint 6  0         0        pi/2
          Joint 7  0.088     0        pi/2
          Flange   0         0.107    0

      Craig's transform of row i is Rot_x(alpha) Trans_x(a) Rot_z(theta_i)
      Trans_z(d), so joint i's <origin> below is Rot_x(alpha) Trans_x(a)
      Trans_z(d): xyz = (a, 0, 0) + Rot_x(alpha) (0, 0, d), rpy = (alpha, 0, 0),
      axis z. Each link frame panda_linkI is Craig frame i.

  [L] Joint limits: same page, table "Limits for Panda" (joint space):
      q_min, q_max (rad), dq_max (rad/s, URDF velocity) and tau_j,max
      (N m, URDF effort).

  [D] Inertial parameters: C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano,
      A. De Luca, "Dynamic identification of the Franka Emika Panda robot with
      retrieval of feasible parameters using penalty-based optimization",
      IEEE RA-L 4(4):4147-4154, 2019, Supplementary Material, Tables VIII and
      IX, as transcribed by the authors in
      marcocognetti/FrankaEmikaPandaDynModel,
      matlab/ConvertDynPars2VREP/DynPars2VREP.m (commit
      04d453de704a14b47462dcb12f8573a0d0278876): mass m (kg), centre of mass
      in the link frame (m), and the inertia tensor about the centre of mass
      in axes parallel to the link frame (kg m^2), given there as
      [Ixx Ixy Ixz Iyy Iyz Izz]. Link 1's centre of mass along joint axis 1
      (z) cannot be identified from joint torques and is 0 in the table.
      Every tensor satisfies the triangle inequalities (the tightest, link 2,
      by 1.7e-6 kg m^2), so no number was changed. The link masses of the
      base (link 0), of the flange and of the tool frame are not in the
      table: those links carry no <inertial> (massless; the base is fixed).
      The paper's friction model (a sigmoid per joint) is not of the URDF's
      viscous/Coulomb form and is left out: no <dynamics> elements.
-->
<robot name="panda">
  <link name="panda_link0"/>

  <!-- [D] link 1 -->
  <link name="panda_link1">
    <inertial>
      <origin xyz="3.875e-03 2.081e-03 0" rpy="0 0 0"/>
      <mass value="4.970684"/>
      <inertia ixx="7.0337e-01" ixy="-1.3900e-04" ixz="6.7720e-03" iyy="7.0661e-01" iyz="1.9169e-02" izz="9.1170e-03"/>
    </inertial>
  </link>
  <!-- [K] row Joint 1; [L] joint 1 -->
  <joint name="panda_joint1" type="revolute">
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.1750"/>
  </joint>

  <!-- [D] link 2 -->
  <link name="panda_link2">
    <inertial>
      <origin xyz="-3.141e-03 -2.872e-02 3.495e-03" rpy="0 0 0"/>
      <mass value="0.646926"/>
      <inertia ixx="7.9620e-03" ixy="-3.9250e-03" ixz="1.0254e-02" iyy="2.8110e-02" iyz="7.0400e-04" izz="2.5995e-02"/>
    </inertial>
  </link>
  <!-- [K] row Joint 2 (alpha = -pi/2); [L] joint 2 -->
  <joint name="panda_joint2" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.1750"/>
  </joint>

  <!-- [D] link 3 -->
  <link name="panda_link3">
    <inertial>
      <origin xyz="2.7518e-02 3.9252e-02 -6.6502e-02" rpy="0 0 0"/>
      <mass value="3.228604"/>
      <inertia ixx="3.7242e-02" ixy="-4.7610e-03" ixz="-1.1396e-02" iyy="3.6155e-02" iyz="-1.2805e-02" izz="1.0830e-02"/>
    </inertial>
  </link>
  <!-- [K] row Joint 3 (d = 0.316, alpha = pi/2); [L] joint 3 -->
  <joint name="panda_joint3" type="revolute">
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.1750"/>
  </joint>

  <!-- [D] link 4 -->
  <link name="panda_link4">
    <inertial>
      <origin xyz="-5.317e-02 1.04419e-01 2.7454e-02" rpy="0 0 0"/>
      <mass value="3.587895"/>
      <inertia ixx="2.5853e-02" ixy="7.7960e-03" ixz="-1.3320e-03" iyy="1.9552e-02" iyz="8.6410e-03" izz="2.8323e-02"/>
    </inertial>
  </link>
  <!-- [K] row Joint 4 (a = 0.0825, alpha = pi/2); [L] joint 4 -->
  <joint name="panda_joint4" type="revolute">
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.1750"/>
  </joint>

  <!-- [D] link 5 -->
  <link name="panda_link5">
    <inertial>
      <origin xyz="-1.1953e-02 4.1065e-02 -3.8437e-02" rpy="0 0 0"/>
      <mass value="1.225946"/>
      <inertia ixx="3.5549e-02" ixy="-2.1170e-03" ixz="-4.0370e-03" iyy="2.9474e-02" iyz="2.2900e-04" izz="8.6270e-03"/>
    </inertial>
  </link>
  <!-- [K] row Joint 5 (a = -0.0825, d = 0.384, alpha = -pi/2); [L] joint 5 -->
  <joint name="panda_joint5" type="revolute">
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.6100"/>
  </joint>

  <!-- [D] link 6 -->
  <link name="panda_link6">
    <inertial>
      <origin xyz="6.0149e-02 -1.4117e-02 -1.0517e-02" rpy="0 0 0"/>
      <mass value="1.666555"/>
      <inertia ixx="1.9640e-03" ixy="1.0900e-04" ixz="-1.1580e-03" iyy="4.3540e-03" iyz="3.4100e-04" izz="5.4330e-03"/>
    </inertial>
  </link>
  <!-- [K] row Joint 6 (alpha = pi/2); [L] joint 6 -->
  <joint name="panda_joint6" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.6100"/>
  </joint>

  <!-- [D] link 7 -->
  <link name="panda_link7">
    <inertial>
      <origin xyz="1.0517e-02 -4.252e-03 6.1597e-02" rpy="0 0 0"/>
      <mass value="7.35522e-01"/>
      <inertia ixx="1.2516e-02" ixy="-4.2800e-04" ixz="-1.1960e-03" iyy="1.0027e-02" iyz="-7.4100e-04" izz="4.8150e-03"/>
    </inertial>
  </link>
  <!-- [K] row Joint 7 (a = 0.088, alpha = pi/2); [L] joint 7 -->
  <joint name="panda_joint7" type="revolute">
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.6100"/>
  </joint>

  <!-- [K] row Flange (d = 0.107): the flange frame, fixed to link 7 -->
  <link name="panda_link8"/>
  <joint name="panda_joint8" type="fixed">
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
  </joint>

  <!-- The tool frame, at the flange -->
  <link name="panda_tool"/>
  <joint name="panda_tool_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="panda_link8"/>
    <child link="panda_tool"/>
  </joint>
</robot>
