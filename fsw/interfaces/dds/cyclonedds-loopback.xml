<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS configuration for a loopback-only host: every participant binds to the loopback
     interface, multicast is off (lo often lacks the MULTICAST flag, and traffic must not leave the
     machine), and discovery goes by unicast to the participant ports on 127.0.0.1.
     Select it with  CYCLONEDDS_URI=file://<repo>/fsw/interfaces/dds/cyclonedds-loopback.xml
     (see docs/ground.md). Up to MaxAutoParticipantIndex + 1 participants per domain. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <DontRoute>true</DontRoute>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1" />
      </Peers>
    </Discovery>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
