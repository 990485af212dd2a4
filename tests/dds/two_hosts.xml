<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on the two test hosts of tests/dds/two_hosts.sh: the one non-loopback interface of
     the host (the veth end), unicast discovery of both hosts' addresses, no multicast. A real
     deployment names its interface and its peers the same way (docs/several-hosts.md). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="10.231.0.1"/>
        <Peer address="10.231.0.2"/>
      </Peers>
    </Discovery>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
