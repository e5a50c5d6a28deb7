<?xml version="1.0" encoding="UTF-8"?>
<!--
  teleop-dds QoS: the paper's delayed condition: every command reaches the servers 1 s after the operator made it.
  Everything as in default.xml, plus data_reader profiles for the servers' command topics
  (teleop/hand/command, teleop/arm/command) whose properties inject delay or faults in
  the reader path (docs/qos.md). A profile named like a topic replaces the default reader
  profile for that topic, so it repeats the default reader QoS.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- UDPv4 only, data-sharing off on every writer and reader: Fast DDS 2.9's shared-memory
         transport and data-sharing lock inter-process mutexes, and a process SIGKILLed while
         it holds one leaves it locked: the other processes on the host then abort about 2 s
         later ("Interprocess mutex timeout when locking"), a robot server among them
         (docs/qos.md). -->
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>teleop_transport</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="teleop_participant" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <!-- Announce quickly at start so the pipeline matches within a second. -->
            <initialAnnouncements>
              <count>10</count>
              <period><sec>0</sec><nanosec>50000000</nanosec></period>
            </initialAnnouncements>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports><transport_id>teleop_transport</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Operator streams (100 Hz to 1 kHz): reliable on a healthy link, but only the
         newest samples matter, so a short KEEP_LAST history never blocks the writer. -->
    <data_writer profile_name="teleop_default_writer" is_default_profile="true">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>20</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <data_sharing><kind>OFF</kind></data_sharing>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <!-- A stream of 100 Hz or more offers a sample every 50 ms at least. -->
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <!-- Reliable timings (docs/qos.md, "Repairs"): a NACK answered at once (Fast DDS's
           default: 5 ms), so a repair comes before the lost sample leaves the 20-sample
           history; a sent sample's NACKs ignored for 3 ms instead of none, which keeps a
           timer wake-up per sample off the hop (docs/bench.md). -->
      <times>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec><nanosec>3000000</nanosec></nackSupressionDuration>
      </times>
    </data_writer>

    <data_reader profile_name="teleop_default_reader" is_default_profile="true">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>20</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <data_sharing><kind>OFF</kind></data_sharing>
        <durability><kind>VOLATILE</kind></durability>
        <!-- Readers notice a stream that stops for 100 ms (deadline) or a writer whose
             process is gone for 1 s (liveliness). -->
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
        </liveliness>
      </qos>
      <!-- A heartbeat answered at once (Fast DDS's default: 5 ms): see the writer's times. -->
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- Command topics: EXCLUSIVE ownership. A server obeys one command writer at a time,
         the strongest one alive and within its deadline (docs/qos.md). A backup mapper runs
         with a copy of this file whose strength is lower (50), a supervisor higher (200). -->
    <data_writer profile_name="teleop/hand/command">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>20</depth></historyQos>
      </topic>
      <qos>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>100</value></ownershipStrength>
        <reliability><kind>RELIABLE</kind></reliability>
        <data_sharing><kind>OFF</kind></data_sharing>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <!-- A stream of 100 Hz or more offers a sample every 50 ms at least. -->
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec><nanosec>3000000</nanosec></nackSupressionDuration>
      </times>
    </data_writer>

    <data_writer profile_name="teleop/arm/command">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>20</depth></historyQos>
      </topic>
      <qos>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>100</value></ownershipStrength>
        <reliability><kind>RELIABLE</kind></reliability>
        <data_sharing><kind>OFF</kind></data_sharing>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <!-- A stream of 100 Hz or more offers a sample every 50 ms at least. -->
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec><nanosec>3000000</nanosec></nackSupressionDuration>
      </times>
    </data_writer>

    <data_reader profile_name="teleop/hand/command">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>20</depth></historyQos>
      </topic>
      <qos>
        <!-- One command writer at a time: the owner (docs/qos.md). -->
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <reliability><kind>RELIABLE</kind></reliability>
        <data_sharing><kind>OFF</kind></data_sharing>
        <durability><kind>VOLATILE</kind></durability>
        <!-- Readers notice a stream that stops for 100 ms (deadline) or a writer whose
             process is gone for 1 s (liveliness). -->
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
        </liveliness>
      </qos>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
      <!-- Fast DDS 2.9.1 reads propertiesPolicy only as a direct child of data_reader. -->
      <propertiesPolicy>
        <properties>
          <property><name>teleop.delay.ms</name><value>1000</value></property>
        </properties>
      </propertiesPolicy>
    </data_reader>

    <data_reader profile_name="teleop/arm/command">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>20</depth></historyQos>
      </topic>
      <qos>
        <!-- One command writer at a time: the owner (docs/qos.md). -->
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <reliability><kind>RELIABLE</kind></reliability>
        <data_sharing><kind>OFF</kind></data_sharing>
        <durability><kind>VOLATILE</kind></durability>
        <!-- Readers notice a stream that stops for 100 ms (deadline) or a writer whose
             process is gone for 1 s (liveliness). -->
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
        </liveliness>
      </qos>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
      <!-- Fast DDS 2.9.1 reads propertiesPolicy only as a direct child of data_reader. -->
      <propertiesPolicy>
        <properties>
          <property><name>teleop.delay.ms</name><value>1000</value></property>
        </properties>
      </propertiesPolicy>
    </data_reader>
  </profiles>
</dds>
