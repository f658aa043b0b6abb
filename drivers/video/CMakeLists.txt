amaius_library(amaius_video
  SOURCES ffmpeg_util.cc h264_encoder.cc video_decoder.cc video_file_reader.cc video_file_writer.cc
  DEPS amaius_core PkgConfig::FFMPEG opencv_core)

amaius_test(video_test
  SOURCES video_decoder_test.cc video_file_test.cc
  DEPS amaius_video opencv_imgproc)

amaius_fuzzer(video_decoder_fuzz SOURCES video_decoder_fuzz.cc DEPS amaius_video opencv_imgproc)
