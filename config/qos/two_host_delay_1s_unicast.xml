<?xml version="1.0" encoding="UTF-8"?>
<!--
  teleop-dds QoS for two hosts, the paper's delayed condition: delay_1s.xml over the transport
  and discovery of unicast_peers.xml (UDPv4, initial peers, no multicast).
  A TEMPLATE like unicast_peers.xml: the deploy scripts fill @TELEOP_PEER@ (option peer ADDR).
  Every command reaches the servers 1 s after the operator made it: data_reader profiles for
  teleop/hand/command and teleop/arm/command carry teleop.delay.ms = 1000 (docs/qos.md) and
  repeat the default reader QoS (a profile named like a topic replaces the default one).
  Writer and reader QoS (reliability, history, durability, deadline, liveliness, publish mode)
  are IDENTICAL to default.xml and delay_1s.xml; data-sharing is OFF everywhere; only the
  transport and discovery differ. Made from unicast_peers.xml and delay_1s.xml: keep them in step.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>teleop_transport</transport_id>
        <type>UDPv4</type>
        <!-- Participant indices announced to on each initial peer (Fast DDS default 4). -->
        <maxInitialPeersRange>10</maxInitialPeersRange>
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
          <!-- Listening on a unicast discovery locator of our own (port 0: the well-known
               port of this participant's index) replaces the default multicast one. -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>0.0.0.0</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>@TELEOP_PEER@</address></udpv4></locator>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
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
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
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
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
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
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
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
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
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
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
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
          <!-- The delay counts from the operator's source timestamp, so the two hosts' clocks
               must agree to well under a millisecond (chrony, docs/deploy.md). Without clock
               sync, uncomment: the delay then counts from the reception on the robot host. -->
          <!-- <property><name>teleop.delay.reference</name><value>reception</value></property> -->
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
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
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
          <!-- The delay counts from the operator's source timestamp, so the two hosts' clocks
               must agree to well under a millisecond (chrony, docs/deploy.md). Without clock
               sync, uncomment: the delay then counts from the reception on the robot host. -->
          <!-- <property><name>teleop.delay.reference</name><value>reception</value></property> -->
        </properties>
      </propertiesPolicy>
    </data_reader>
  </profiles>
</dds>
