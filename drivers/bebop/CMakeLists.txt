amaius_library(amaius_bebop
  SOURCES acked_sender.cc arcommands.cc arnetwork.cc bebop_link.cc bebop_navdata.cc discovery.cc
          rtcp.cc rtp_depacketizer.cc rtp_packetizer.cc
  DEPS amaius_core amaius_link)

amaius_test(bebop_test SOURCES bebop_protocol_test.cc rtp_test.cc DEPS amaius_bebop)

amaius_fuzzer(arnetwork_fuzz SOURCES arnetwork_fuzz.cc DEPS amaius_bebop)
amaius_fuzzer(arcommands_fuzz SOURCES arcommands_fuzz.cc DEPS amaius_bebop)
amaius_fuzzer(rtp_fuzz SOURCES rtp_fuzz.cc DEPS amaius_bebop)
amaius_fuzzer(discovery_fuzz SOURCES discovery_fuzz.cc DEPS amaius_bebop)
