<?xml version="1.0"?>
<!--
  The manipulator of the paper's mini hydraulic excavator: base (swing bracket), boom, stick
  and bucket on four revolute joints, the payload as a point mass at the bucket's centre of
  mass. Every number comes from the parameter file, as params.yaml beside a copy of this file.

  Frames are the paper's: `inertial` is frame I, y up (g = [0, -g, 0], eq. 16), hung under a
  z-up `world` (REP 103) by +90 deg about x. Swing turns about y1; boom, stick, bucket about
  their z axes, with x along the link from its joint to the next point (eqs. 34-39).
  Frames point_0..point_4 are the paper's points (point_4: the bucket tooth tip).
-->
<robot name="mini_excavator" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="payload_mass" default="0"/>
  <!-- The package writes the parameter file's checked numbers beside a copy of this file as
       params.yaml: no user text ever reaches an expression (SECURITY.md). -->
  <xacro:property name="p" value="${xacro.load_yaml('params.yaml')}"/>
  <xacro:property name="payload_mass" value="${float('$(arg payload_mass)')}"/>
  <xacro:property name="chain" value="${p['chain']}"/>
  <xacro:property name="links" value="${p['links']}"/>
  <xacro:property name="limits" value="${p['limits']}"/>
  <xacro:property name="l_12" value="${chain['l_12']['value']}"/>
  <xacro:property name="l_23" value="${chain['l_23']['value']}"/>
  <xacro:property name="l_34" value="${chain['l_34']['value']}"/>
  <!-- The bucket's drawn width: its W_f, or, for a file without a bucket section, 0.8 l_34
       (a picture only: visuals carry no mass). -->
  <xacro:property name="W_f" value="${p['bucket']['W_f']['value'] if 'bucket' in p else 0.8 * l_34}"/>

  <material name="machine_yellow"><color rgba="0.96 0.69 0.05 1"/></material>
  <material name="steel"><color rgba="0.25 0.25 0.27 1"/></material>
  <material name="track"><color rgba="0.10 0.10 0.11 1"/></material>
  <material name="soil"><color rgba="0.45 0.30 0.16 1"/></material>

  <!-- Centre of mass at l_(i-1)CGi, alpha_i (Table 1), inertia about it (Table 2). The
       products are the tensor's off-diagonal entries, as in excavator.parameters. -->
  <xacro:macro name="paper_inertial" params="link">
    <xacro:property name="l" value="${links[link]}"/>
    <xacro:property name="alpha" value="${l['com_side']['value'] * radians(l['com_angle']['value'])}"/>
    <xacro:property name="i" value="${l['inertia']['value']}"/>
    <inertial>
      <origin xyz="${l['com_distance']['value'] * cos(alpha)} ${l['com_distance']['value'] * sin(alpha)} 0" rpy="0 0 0"/>
      <mass value="${l['mass']['value']}"/>
      <inertia ixx="${i[0]}" iyy="${i[1]}" izz="${i[2]}" ixy="${i[3]}" ixz="${i[4]}" iyz="${i[5]}"/>
    </inertial>
  </xacro:macro>

  <!-- A box from (x1, y1) to (x2, y2) in the link's xy plane: drawing only. -->
  <xacro:macro name="segment" params="x1 y1 x2 y2 width depth material:=machine_yellow">
    <visual>
      <origin xyz="${(x1 + x2) / 2} ${(y1 + y2) / 2} 0" rpy="0 0 ${atan2(y2 - y1, x2 - x1)}"/>
      <geometry><box size="${sqrt((x2 - x1)**2 + (y2 - y1)**2) + width} ${width} ${depth}"/></geometry>
      <material name="${material}"/>
    </visual>
  </xacro:macro>

  <xacro:macro name="revolute" params="name parent child xyz axis">
    <joint name="${name}" type="revolute">
      <parent link="${parent}"/>
      <child link="${child}"/>
      <origin xyz="${xyz}" rpy="0 0 0"/>
      <axis xyz="${axis}"/>
      <!-- Joint limits are an assumption of the parameter file, not the paper's. -->
      <limit lower="${radians(limits[name]['value'][0])}" upper="${radians(limits[name]['value'][1])}" effort="1e6" velocity="2"/>
    </joint>
  </xacro:macro>

  <xacro:macro name="point" params="index parent xyz">
    <link name="point_${index}"/>
    <joint name="point_${index}_joint" type="fixed">
      <parent link="${parent}"/>
      <child link="point_${index}"/>
      <origin xyz="${xyz}" rpy="0 0 0"/>
    </joint>
  </xacro:macro>

  <link name="world"/>
  <joint name="world_to_inertial" type="fixed">
    <parent link="world"/>
    <child link="inertial"/>
    <origin xyz="0 0 0" rpy="${pi / 2} 0 0"/>
  </joint>
  <!-- Frame I. The house behind the swing pin and the undercarriage below it are drawing
       only here: they are not bodies of this model (the whole machine, with its slew, is
       built in excavator.dynamics.whole_machine). Where the parameter file has a
       whole_machine section they are drawn from it, at slew 0: its points are in the ground
       frame G, and point 0 (frame I's origin) is at its swing_pin. -->
  <xacro:macro name="ground_box" params="body colour">
    <xacro:property name="b" value="${p['whole_machine'][body]}"/>
    <visual>
      <origin xyz="${b['com']['value'][0] - x0} ${b['com']['value'][1] - y0} 0" rpy="0 0 0"/>
      <geometry><box size="${b['size']['value'][0]} ${b['size']['value'][1]} ${b['size']['value'][2]}"/></geometry>
      <material name="${colour}"/>
    </visual>
  </xacro:macro>
  <link name="inertial">
    <xacro:if value="${'whole_machine' in p}">
      <xacro:property name="x0" value="${p['whole_machine']['swing_pin']['value'][0]}"/>
      <xacro:property name="y0" value="${p['whole_machine']['swing_pin']['value'][1]}"/>
      <xacro:property name="blade" value="${p['whole_machine']['blade']}"/>
      <xacro:property name="width" value="${p['whole_machine']['undercarriage']['size']['value'][2]}"/>
      <xacro:ground_box body="house" colour="steel"/>
      <xacro:ground_box body="counterweight" colour="steel"/>
    </xacro:if>
    <xacro:unless value="${'whole_machine' in p}">
      <visual>
        <origin xyz="-0.95 -0.05 0" rpy="0 0 0"/>
        <geometry><box size="1.5 0.5 1.3"/></geometry>
        <material name="steel"/>
      </visual>
      <visual>
        <origin xyz="-0.85 -0.62 0" rpy="0 0 0"/>
        <geometry><box size="1.7 0.56 1.4"/></geometry>
        <material name="track"/>
      </visual>
    </xacro:unless>
  </link>

  <!-- The undercarriage and the blade stay on the ground when the house slews: a link of
       their own, frame I's twin at slew 0. -->
  <xacro:if value="${'whole_machine' in p}">
    <joint name="world_to_undercarriage" type="fixed">
      <parent link="world"/>
      <child link="undercarriage"/>
      <origin xyz="0 0 0" rpy="${pi / 2} 0 0"/>
    </joint>
    <link name="undercarriage">
      <xacro:property name="x0" value="${p['whole_machine']['swing_pin']['value'][0]}"/>
      <xacro:property name="y0" value="${p['whole_machine']['swing_pin']['value'][1]}"/>
      <xacro:property name="blade" value="${p['whole_machine']['blade']}"/>
      <xacro:property name="width" value="${p['whole_machine']['undercarriage']['size']['value'][2]}"/>
      <xacro:ground_box body="undercarriage" colour="track"/>
      <visual>
        <origin xyz="${blade['edge']['value'] - x0} ${blade['com_up']['value'][1] - y0} 0" rpy="0 0 0"/>
        <geometry><box size="0.06 ${blade['height']['value']} ${width}"/></geometry>
        <material name="machine_yellow"/>
      </visual>
    </link>
  </xacro:if>

  <xacro:property name="a1" value="${chain['l_01']['value'] * cos(radians(chain['delta_L3']['value']))}"/>
  <xacro:property name="b1" value="${chain['l_01']['value'] * sin(radians(chain['delta_L3']['value']))}"/>

  <xacro:revolute name="swing" parent="inertial" child="base" xyz="0 0 0" axis="0 1 0"/>
  <link name="base">
    <xacro:paper_inertial link="base"/>
    <xacro:segment x1="0" y1="-0.12" x2="${a1}" y2="${b1}" width="0.16" depth="0.30"/>
  </link>
  <xacro:point index="0" parent="base" xyz="0 0 0"/>

  <xacro:revolute name="boom" parent="base" child="boom" xyz="${a1} ${b1} 0" axis="0 0 1"/>
  <xacro:property name="boom_bend" value="${links['boom']['com_side']['value'] * radians(links['boom']['com_angle']['value'])}"/>
  <xacro:property name="boom_apex" value="${links['boom']['com_distance']['value']}"/>
  <link name="boom">
    <xacro:paper_inertial link="boom"/>
    <xacro:segment x1="0" y1="0" x2="${boom_apex * cos(boom_bend)}" y2="${boom_apex * sin(boom_bend)}" width="0.16" depth="0.14"/>
    <xacro:segment x1="${boom_apex * cos(boom_bend)}" y1="${boom_apex * sin(boom_bend)}" x2="${l_12}" y2="0" width="0.14" depth="0.14"/>
  </link>
  <xacro:point index="1" parent="boom" xyz="0 0 0"/>

  <xacro:revolute name="stick" parent="boom" child="stick" xyz="${l_12} 0 0" axis="0 0 1"/>
  <link name="stick">
    <xacro:paper_inertial link="stick"/>
    <xacro:segment x1="-0.25" y1="0.09" x2="${l_23}" y2="0" width="0.11" depth="0.11"/>
  </link>
  <xacro:point index="2" parent="stick" xyz="0 0 0"/>

  <xacro:revolute name="bucket" parent="stick" child="bucket" xyz="${l_23} 0 0" axis="0 0 1"/>
  <xacro:property name="bucket_side" value="${links['bucket']['com_side']['value']}"/>
  <link name="bucket">
    <xacro:paper_inertial link="bucket"/>
    <xacro:segment x1="0" y1="0" x2="${0.4 * l_34}" y2="${bucket_side * 0.42 * l_34}" width="0.04" depth="${W_f}"/>
    <xacro:segment x1="${0.4 * l_34}" y1="${bucket_side * 0.42 * l_34}" x2="${l_34}" y2="0" width="0.04" depth="${W_f}"/>
    <xacro:segment x1="0" y1="0" x2="${0.3 * l_34}" y2="${bucket_side * 0.1 * l_34}" width="0.10" depth="0.12"/>
  </link>
  <xacro:point index="3" parent="bucket" xyz="0 0 0"/>
  <xacro:point index="4" parent="bucket" xyz="${l_34} 0 0"/>

  <!-- The payload (eq. 32): a point mass at the bucket's centre of mass, no inertia of its own. -->
  <xacro:property name="bucket_com_angle" value="${bucket_side * radians(links['bucket']['com_angle']['value'])}"/>
  <xacro:property name="bucket_com" value="${links['bucket']['com_distance']['value']}"/>
  <link name="payload">
    <xacro:if value="${payload_mass > 0}">
      <inertial>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <mass value="${payload_mass}"/>
        <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
      </inertial>
      <visual>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry><box size="${0.5 * l_34} ${0.12 * l_34} ${0.9 * W_f}"/></geometry>
        <material name="soil"/>
      </visual>
    </xacro:if>
  </link>
  <joint name="payload_joint" type="fixed">
    <parent link="bucket"/>
    <child link="payload"/>
    <origin xyz="${bucket_com * cos(bucket_com_angle)} ${bucket_com * sin(bucket_com_angle)} 0" rpy="0 0 0"/>
  </joint>
</robot>
