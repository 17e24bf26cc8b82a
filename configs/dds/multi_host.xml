<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS 0.10 configuration EXAMPLE: drones on several machines (one or more drone
  processes per machine) on one network without multicast (typical of Wi-Fi and mesh radios,
  which handle multicast badly). Copy it, then edit the two marked places on every machine:

    1. NetworkInterface name: the interface facing the other drones (`ip -br addr`), e.g. wlan0.
    2. Peers: the address of every machine of the swarm (this one included; listing it lets the
       processes of this machine find each other too). Hostnames work if they resolve.

  Use:  CYCLONEDDS_URI=file:///path/to/multi_host.xml swarmplan agent ...
  All machines must use the same domain id. Latency figures (receive time - stamp) need the
  clocks synchronized (chrony/NTP, better PTP); without that they measure the clock offset too.

  - ParticipantIndex auto / MaxAutoParticipantIndex 32: up to 33 drone processes per machine;
    Cyclone probes the discovery ports of indices 0..32 on each peer (raise both sides together).
  - Multicast off everywhere; discovery and data are unicast to the peers.
  - With multicast-capable wired networks, delete AllowMulticast and Peers instead: SPDP
    multicast discovery then needs no peer list.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <!-- 1. EDIT: the interface towards the other drones -->
        <NetworkInterface name="wlan0" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- Trajectories (100 points ~ 2.5 kB) fit one datagram; keep the default sizes. -->
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <!-- 2. EDIT: every machine of the swarm -->
        <Peer address="192.168.10.11" />
        <Peer address="192.168.10.12" />
        <Peer address="192.168.10.13" />
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
