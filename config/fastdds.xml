<?xml version="1.0" encoding="UTF-8" ?>
<!--
  A Fast DDS profile for steer_tyre_node and steer_axle_node at high input rates (opt-in):
    export FASTRTPS_DEFAULT_PROFILES_FILE=$share/config/fastdds.xml
  before ros2 run, in the environment of the node only.

  Its one setting, for every reliable writer of the process: Fast DDS ignores a reader's NACK of
  a sample for 10 ms after sending it (nack_supression_duration; Fast DDS' default is 0). With
  0, every sample sent to a reader restarts a timer that expires at once, and each restart
  wakes Fast DDS' event thread (dds.ev): at 1 kHz with all outputs subscribed, 46 us per input
  of the wheel node's CPU and 109 to 135 us of the axle node's went to that thread. With 10 ms
  the timer is still running when the next sample is sent, so it wakes the thread once in 10 ms
  per writer. What it costs: a reader's request to resend a lost sample within 10 ms of its
  sending is ignored, and the sample is sent again when the reader asks again, after a later
  heartbeat of the writer (at the latest its periodic one, every 3 s); the outputs' KEEP_LAST
  history of 1000 holds 1 s of them at 1 kHz. Measured in doc/performance.md ("Steered axle
  node").
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="steer_tyre_kinematics_writer" is_default_profile="true">
      <times>
        <nackSupressionDuration>
          <sec>0</sec>
          <nanosec>10000000</nanosec>
        </nackSupressionDuration>
      </times>
    </data_writer>
  </profiles>
</dds>
