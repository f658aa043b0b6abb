amaius_library(amaius_journal
  SOURCES journal_records.cc journal_replay.cc journal_writer.cc record_file.cc
  DEPS amaius_core)

amaius_test(journal_test SOURCES journal_test.cc DEPS amaius_journal)

amaius_fuzzer(journal_fuzz SOURCES journal_fuzz.cc DEPS amaius_journal)
