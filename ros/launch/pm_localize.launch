<!-- pm_localize_node in AMCL's place (docs/ros.md, "Running on a ROS robot"):
       roslaunch pm_localize pm_localize.launch map_file:=/maps/site.pmmap scan:=/base_scan
     or, with map_server publishing the map:
       roslaunch pm_localize pm_localize.launch use_map_topic:=true
     The topics and parameters are AMCL's: a launch file written for AMCL changes
     pkg="amcl" type="amcl" into pkg="pm_localize" type="pm_localize_node" and adds the
     config and map_file parameters; AMCL's particle-filter parameters are accepted and
     reported as ignored. -->
<launch>
  <arg name="map_file" default=""/>
  <arg name="use_map_topic" default="false"/>
  <arg name="config" default="$(find pm_localize)/../pm-localize/configs/radish.ini"/>
  <arg name="scan" default="scan"/>
  <arg name="points" default="points"/>  <!-- a 3D lidar's PointCloud2, with a [lidar3d] config -->
  <arg name="global_frame_id" default="map"/>
  <arg name="odom_frame_id" default="odom"/>
  <arg name="base_frame_id" default="base_link"/>
  <arg name="transform_tolerance" default="0.1"/>
  <arg name="node_name" default="pm_localize"/>

  <node pkg="pm_localize" type="pm_localize_node" name="$(arg node_name)" output="screen">
    <remap from="scan" to="$(arg scan)"/>
    <remap from="points" to="$(arg points)"/>
    <param name="config" value="$(arg config)"/>
    <param name="map_file" value="$(arg map_file)"/>
    <param name="use_map_topic" value="$(arg use_map_topic)"/>
    <param name="global_frame_id" value="$(arg global_frame_id)"/>
    <param name="odom_frame_id" value="$(arg odom_frame_id)"/>
    <param name="base_frame_id" value="$(arg base_frame_id)"/>
    <param name="transform_tolerance" value="$(arg transform_tolerance)"/>
  </node>
</launch>
