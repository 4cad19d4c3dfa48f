// CarmenStream gives parseCarmenLog's records, params, error and line numbers (on the real
// Intel log: carmen_dataset_test.cpp), and keeps what came before compressed data that
// breaks off.
#include <gtest/gtest.h>

#include "compress_test_util.hpp"
#include "pm/carmen/carmen.hpp"
#include "pm/io/compressed.hpp"
#include "pm/io/error.hpp"
#include "pm_test_util.hpp"

namespace pm::carmen {
namespace {

using io::InputError;
using io::compress_test::bzip2Stream;
using io::compress_test::gzipMember;
using io::compress_test::sampleLog;

void expectSameLog(const std::string& path, const CarmenLog& whole, const CarmenReadOptions& opts) {
  CarmenStream stream(path, opts);
  CarmenItem item;
  std::size_t k = 0;
  while (stream.next(item)) {
    ASSERT_LT(k, whole.records.size());
    const CarmenRecord& r = whole.records[k++];
    ASSERT_EQ(r.type, item.type) << k;
    if (r.type == CarmenRecord::Type::kOdom) {
      const CarmenOdom& o = whole.odometry[r.index];
      EXPECT_EQ(o.line, item.odom.line);
      EXPECT_EQ(o.x, item.odom.x);
      EXPECT_EQ(o.logger_ts, item.odom.logger_ts);
    } else {
      const CarmenLaser& l = whole.lasers[r.index];
      EXPECT_EQ(l.line, item.laser.line);
      EXPECT_EQ(l.ranges, item.laser.ranges);
      EXPECT_EQ(l.angle_step_rad, item.laser.angle_step_rad);
      EXPECT_EQ(l.range_max_m, item.laser.range_max_m);
      EXPECT_EQ(l.robot_pose.theta, item.laser.robot_pose.theta);
      EXPECT_EQ(l.ipc_ts, item.laser.ipc_ts);
    }
  }
  EXPECT_EQ(k, whole.records.size());
  EXPECT_EQ(stream.info().error, whole.error);
  EXPECT_EQ(stream.info().params, whole.params);
  EXPECT_EQ(stream.info().lines_read, whole.lines_read);
  EXPECT_EQ(stream.info().ignored, whole.ignored);
}

TEST(CarmenStream, GivesParseCarmenLogsRecordsErrorsAndLines) {
  const std::string dir = test::makeTempDir("io_stream");
  std::string text = sampleLog(5000, 5);
  text += "SYNC 1 2 3\nFLASER 4 1 2 x 4 1 2 0.1 1 2 0.1 5 h 5\n" + sampleLog(10, 6);
  test::writeFile(dir + "/bad.clf.gz", gzipMember(text));
  for (const bool stop : {true, false}) {
    CarmenReadOptions opts;
    opts.stop_at_first_error = stop;
    const CarmenLog whole = parseCarmenLog(text, dir + "/bad.clf.gz", opts);
    EXPECT_FALSE(whole.error.empty());
    expectSameLog(dir + "/bad.clf.gz", whole, opts);
  }
}

TEST(CarmenStream, ALogWithoutARecordIsReadCarmenLogsError) {
  const std::string dir = test::makeTempDir("io_stream");
  test::writeFile(dir + "/empty.clf", "# nothing\nPARAM a b\n");
  const std::string whole = test::thrownMessage<InputError>([&] { readCarmenLog(dir + "/empty.clf"); });
  EXPECT_NE(whole.find("no ODOM or laser record"), std::string::npos) << whole;
  CarmenStream s(dir + "/empty.clf");
  CarmenItem item;
  EXPECT_EQ(test::thrownMessage<InputError>([&] { s.next(item); }), whole);
}

// A compressed log cut short is a cut log, as a cut rawlog or bag is: the records before
// the cut come out, error says where and why, and the line the cut falls in is not
// parsed. Before the first record there is nothing to keep. Damage is still an error
// (ABrokenStreamIsReadWholeFilesErrorAfterTheTextBeforeIt).
TEST(CarmenStream, CompressedLogCutShortKeepsTheRecordsBeforeTheCut) {
  const std::string dir = test::makeTempDir("io_stream");
  const std::string text = sampleLog(6000, 3);
  const std::string gz = gzipMember(text);
  test::writeFile(dir + "/cut.clf.gz", gz.substr(0, gz.size() / 2));
  const std::string bz = bzip2Stream(text, 1);
  test::writeFile(dir + "/cut.clf.bz2", bz.substr(0, bz.size() * 2 / 3));
  for (const char* name : {"cut.clf.gz", "cut.clf.bz2"}) {
    const std::string path = dir + "/" + name;
    const std::string why = test::thrownMessage<InputError>([&] { io::readWholeFile(path); });
    const CarmenLog log = readCarmenLog(path);
    EXPECT_EQ(log.error, why) << name;
    ASSERT_GT(log.lasers.size(), 100u) << name;
    ASSERT_LT(log.lasers.size(), 6000u) << name;
    // Every record kept is the whole log's, complete (the last one included).
    const CarmenLog whole = parseCarmenLog(text, path);
    for (std::size_t i = 0; i < log.lasers.size(); ++i) {
      ASSERT_EQ(log.lasers[i].ranges, whole.lasers[i].ranges) << name << " " << i;
      ASSERT_EQ(log.lasers[i].logger_ts, whole.lasers[i].logger_ts) << name << " " << i;
    }
  }
  test::writeFile(dir + "/head.clf.gz", gz.substr(0, 20));
  const std::string head =
      test::thrownMessage<InputError>([&] { readCarmenLog(dir + "/head.clf.gz"); });
  EXPECT_NE(head.find("truncated gzip stream"), std::string::npos) << head;
}

}  // namespace
}  // namespace pm::carmen
