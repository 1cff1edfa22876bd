<!-- Hardware in the loop without a robot, in one command: jackal_sim_node and the
     velocity-step example driving it through jackal_ros.
       roslaunch aidrive_ros hil.launch out:=/tmp/hil
     (needs a running roscore; roslaunch starts one if none answers) -->
<launch>
  <arg name="out" default="/tmp/aidrive_hil" doc="absolute output directory (log.csv)"/>
  <include file="$(find aidrive_ros)/launch/jackal_sim.launch"/>
  <node pkg="aidrive_ros" type="aidrive_node" name="aidrive" output="screen" required="true"
        args="run $(find aidrive_ros)/examples/hil_velocity_step.yaml --set plant.type=jackal_ros --out $(arg out) --no-plot"/>
</launch>
