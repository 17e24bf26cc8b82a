<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS 0.10 configuration: every drone process on ONE host, over the loopback interface.
  Use:  CYCLONEDDS_URI=file://$PWD/configs/dds/loopback.xml swarmplan ...
  (or pass the file to swarmplan::dds::ParticipantOptions::config).

  - Only lo / 127.0.0.1, multicast off: nothing leaves the host, no multicast routing needed.
  - Discovery by unicast to the peer 127.0.0.1: with no port given Cyclone probes the discovery
    ports of participant indices 0..MaxAutoParticipantIndex on that address.
  - ParticipantIndex auto: each process takes the first free index (one unicast port pair each);
    MaxAutoParticipantIndex 100 lets up to 101 processes share the host (>= 64 drones + tools).
    Ports: 7400 + 250 * domain + 10 + 2 * index, so indices stay below 120 and domains below 232.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1" />
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
