// The float profile (issue 21): persisted through every command that writes a field, loaded at boot,
// written so that a power cut at any byte leaves the old or the new profile, refused whole when it is
// of another version or fails its checks, migrated from the old keys, and CASCADE_TRY stays in RAM.
#include "float_profile.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "control/cascade_params.h"
#include "float_common.h"
#include "profile_store.h"
#include "settings.h"
#include "support/float_rig.h"

namespace fs {
namespace {

using espa::ProfileImage;
using espa::ProfileLoad;
using espa::ProfileStore;
using test::FloatRig;
using test::MemKeyValue;
using test::Reply;

// NVS losing power in the middle of a write: the slot holds the first `tear_at` bytes of the new
// value over whatever it held before (the rest of the old bytes, or nothing), and put fails.
class TearingKeyValue : public MemKeyValue {
 public:
  long tear_at = -1;
  bool put(const char* key, const void* data, size_t len) override {
    if (tear_at < 0) return MemKeyValue::put(key, data, len);
    std::vector<uint8_t> old = values[key];
    const auto* p = static_cast<const uint8_t*>(data);
    std::vector<uint8_t> torn(p, p + tear_at);
    for (size_t i = static_cast<size_t>(tear_at); i < old.size() && i < len; ++i) torn.push_back(old[i]);
    values[key] = torn;
    tear_at = -1;
    return false;
  }
};

ProfileImage withLength(float length_m) {
  control::CascadeParams c;
  c.float_length_m = length_m;
  return espa::captureProfile(espa::Settings{}, c);
}

// The CONFIG_GET reply: the field packets joined, and the end packet.
struct ConfigReply {
  std::string fields;
  std::string end;
};

ConfigReply configGet(FloatRig& rig) {
  const size_t from = rig.all.size();
  rig.command("CONFIG_GET");
  rig.run(1500);
  ConfigReply out;
  for (size_t i = from; i < rig.all.size(); ++i) {
    const Reply& r = rig.all[i];
    if (r.kind != ReplyKind::Data) continue;
    if (r.text.rfind("{\"type\":\"float_profile\",", 0) == 0) out.fields += r.text;
    if (r.text.rfind("{\"type\":\"float_profile_end\"", 0) == 0) out.end = r.text;
  }
  return out;
}

std::string hashOf(const ConfigReply& c) {
  const size_t at = c.end.find("\"hash\":\"");
  return at == std::string::npos ? "" : c.end.substr(at + 8, 8);
}

TEST(FloatProfileTable, TheFirmwareDefaultsAreTheContractsAndEveryFieldIsBound) {
  const ProfileImage d = espa::defaultProfileImage();
  char why[160] = "";
  EXPECT_TRUE(espa::checkProfileImage(d, why, sizeof why)) << why;
  for (size_t i = 0; i < profile::kFieldCount; ++i) {
    const profile::Field& f = profile::kFields[i];
    if (f.type == profile::FieldType::Text) {
      char t[16];
      d.text(i, t, sizeof t);
      EXPECT_STREQ(t, f.default_text) << f.name;
      continue;
    }
    EXPECT_FLOAT_EQ(static_cast<float>(d.number(i)), static_cast<float>(f.default_number)) << f.name;
    // A value written into the image reaches the live state and comes back: the field is bound.
    ProfileImage img = d;
    const double probe = f.min + 0.37 * (f.max - f.min);
    if (f.type == profile::FieldType::I32) {
      img.setI32(i, static_cast<int32_t>(f.max));
    } else {
      img.setF32(i, static_cast<float>(probe));
    }
    espa::Settings s;
    control::CascadeParams c;
    espa::applyProfile(img, s, c);
    EXPECT_TRUE(espa::captureProfile(s, c) == img) << f.name << " is not bound to the live state";
  }
  std::size_t count = 0;
  const control::CascadeParamSpec* specs = control::cascadeParamSpecs(count);
  size_t cascade_fields = 0;
  for (const profile::Field& f : profile::kFields)
    cascade_fields += std::strcmp(f.set_by, "CASCADE_SET") == 0;
  EXPECT_EQ(count, cascade_fields) << "the cascade table is the profile's CASCADE_SET fields";
  for (std::size_t i = 0; i < count; ++i) {
    const int k = espa::findProfileField(specs[i].name);
    ASSERT_GE(k, 0) << specs[i].name;
    EXPECT_EQ(static_cast<double>(specs[i].min),
              static_cast<double>(static_cast<float>(profile::kFields[k].min)));
  }
}

TEST(FloatProfileTable, TheHashIsCrc32OfTheCanonicalText) {
  const char* text = "123456789";
  EXPECT_EQ(espa::crc32(text, 9), 0xCBF43926u);  // the CRC-32 check value
  const ProfileImage d = espa::defaultProfileImage();
  char line[64];
  espa::canonicalLine(d, static_cast<size_t>(espa::findProfileField("float_length_m")), line, sizeof line);
  EXPECT_STREQ(line, "float_length_m=0.600000024\n");
  EXPECT_NE(espa::profileHash(d), espa::profileHash(withLength(0.8f)));
}

TEST(ProfileStoreTest, ARecordRoundTripsAndAlternatesSlots) {
  MemKeyValue kv;
  ProfileStore store(kv);
  ASSERT_TRUE(store.save(withLength(0.7f)));
  ASSERT_TRUE(store.save(withLength(0.8f)));
  EXPECT_EQ(kv.values.count("fp_a"), 1u);
  EXPECT_EQ(kv.values.count("fp_b"), 1u);
  ProfileStore again(kv);
  ProfileImage got;
  char why[120];
  ASSERT_EQ(again.load(got, why, sizeof why), ProfileLoad::Stored);
  EXPECT_TRUE(got == withLength(0.8f));
  EXPECT_EQ(again.sequence(), 2u);
}

TEST(ProfileStoreTest, APowerCutAtEveryByteLeavesTheOldOrTheNewProfileNeverAMix) {
  const ProfileImage old_p = withLength(0.8f);
  const ProfileImage new_p = withLength(0.9f);
  int olds = 0;
  int news = 0;
  for (long k = 0; k <= static_cast<long>(espa::kProfileRecordBytes); ++k) {
    TearingKeyValue kv;
    {
      ProfileStore store(kv);
      ASSERT_TRUE(store.save(withLength(0.7f)));  // fp_a
      ASSERT_TRUE(store.save(old_p));             // fp_b: the profile the float flies
      kv.tear_at = k < static_cast<long>(espa::kProfileRecordBytes) ? k : -1;
      store.save(new_p);  // over fp_a, cut at byte k (or whole)
    }
    ProfileStore after(kv);
    ProfileImage got;
    char why[120] = "";
    ASSERT_EQ(after.load(got, why, sizeof why), ProfileLoad::Stored) << "cut at byte " << k << ": " << why;
    const bool is_old = got == old_p;
    const bool is_new = got == new_p;
    EXPECT_TRUE(is_old || is_new) << "cut at byte " << k << " left a mix";
    EXPECT_EQ(is_new, k == static_cast<long>(espa::kProfileRecordBytes)) << "cut at byte " << k;
    olds += is_old;
    news += is_new;
  }
  EXPECT_EQ(news, 1);
  EXPECT_EQ(olds, static_cast<int>(espa::kProfileRecordBytes));
}

TEST(ProfileStoreTest, AnotherVersionOrValuesThatFailAreRefusedWhole) {
  MemKeyValue kv;
  uint8_t rec[espa::kProfileRecordBytes];
  size_t n = ProfileStore::encode(withLength(0.8f), 7, 2, rec);
  kv.put("fp_a", rec, n);
  ProfileImage got = espa::defaultProfileImage();
  char why[120] = "";
  ProfileStore store(kv);
  EXPECT_EQ(store.load(got, why, sizeof why), ProfileLoad::Refused);
  EXPECT_NE(std::string(why).find("version 2"), std::string::npos) << why;
  EXPECT_TRUE(got == espa::defaultProfileImage()) << "nothing of it applied";

  ProfileImage bad = withLength(0.8f);
  bad.setF32(static_cast<size_t>(espa::findProfileField("water_kg_m3")), 5000.0f);
  n = ProfileStore::encode(bad, 8, profile::kVersion, rec);
  kv.put("fp_b", rec, n);
  ProfileStore store2(kv);
  EXPECT_EQ(store2.load(got, why, sizeof why), ProfileLoad::Refused);
  EXPECT_NE(std::string(why).find("water_kg_m3"), std::string::npos) << why;

  rec[30] ^= 0x40;  // the CRC no longer matches: as if absent, the older (refused v2) record is newest
  kv.put("fp_b", rec, n);
  ProfileStore store3(kv);
  EXPECT_EQ(store3.load(got, why, sizeof why), ProfileLoad::Refused);
  EXPECT_NE(std::string(why).find("version 2"), std::string::npos) << why;
}

class FloatProfileRig : public ::testing::Test {
 protected:
  FloatRig rig;
  bool acked(const char* line, const char* ack) {
    const size_t from = rig.all.size();
    rig.command(line);
    rig.run(600);
    for (size_t i = from; i < rig.all.size(); ++i) {
      if (rig.all[i].kind == ReplyKind::Ack && rig.all[i].text == ack) return true;
    }
    return false;
  }
};

TEST_F(FloatProfileRig, EveryWriterPersistsAndTheProfileSurvivesAReboot) {
  rig.boot();
  ASSERT_TRUE(acked("CASCADE_SET float_length_m 0.8", "CASCADE_SET_RECVD"));
  ASSERT_TRUE(acked("CONFIG_SET syringe_ml 100", "CONFIG_SET_RECVD"));
  ASSERT_TRUE(acked("CONFIG_SET hull_diameter_m 0.15", "CONFIG_SET_RECVD"));
  ASSERT_TRUE(acked("COMPANY_SET TEAM7", "COMPANY_SET_RECVD"));
  ASSERT_TRUE(acked("CONTROLLER_SET pid", "CONTROLLER_SET_RECVD"));
  ASSERT_TRUE(acked("SURFACE_OFFSET 0.2", "SURFACE_OFF_RECVD"));
  ASSERT_TRUE(acked("PROFILE_SET 2 2.6 0.4 0.3 30 200 130", "PROFILE_SET_RECVD"));
  const ConfigReply before = configGet(rig);
  ASSERT_EQ(hashOf(before).size(), 8u) << before.end;
  EXPECT_NE(before.end.find("\"source\":\"stored\""), std::string::npos) << before.end;
  EXPECT_NE(before.end.find("\"experiment\":false"), std::string::npos) << before.end;
  rig.reboot();
  const ConfigReply after = configGet(rig);
  EXPECT_EQ(after.fields, before.fields);
  EXPECT_EQ(hashOf(after), hashOf(before));
  for (const char* v :
       {"\"float_length_m\":0.800000012", "\"syringe_ml\":100", "\"hull_diameter_m\":0.150000006",
        "\"company\":\"TEAM7\"", "\"controller\":\"pid\"", "\"surface_offset_m\":0.200000003",
        "\"deep_bottom_m\":2.5999999", "\"descent_timeout_s\":200"}) {
    EXPECT_NE(after.fields.find(v), std::string::npos) << v << " in " << after.fields;
  }
}

TEST_F(FloatProfileRig, TheHeartbeatCarriesTheHashOfTheLiveProfile) {
  rig.boot();
  ASSERT_TRUE(acked("CASCADE_SET float_length_m 0.8", "CASCADE_SET_RECVD"));
  const std::string hash = hashOf(configGet(rig));
  rig.run(1200);
  bool found = false;
  for (auto it = rig.radio.sent.rbegin(); it != rig.radio.sent.rend() && !found; ++it) {
    ReplyFrame f;
    if (!decodeReplyFrame(it->data(), it->size(), f) || f.kind != static_cast<uint8_t>(ReplyKind::Heartbeat))
      continue;
    EXPECT_EQ(std::string(f.text + kHeartbeatCfgOffset), "CFG " + hash);
    found = true;
  }
  EXPECT_TRUE(found);
}

TEST_F(FloatProfileRig, CascadeTryStaysInRamAndIsNotStoredByALaterSet) {
  rig.boot();
  const std::string stored = hashOf(configGet(rig));
  ASSERT_TRUE(acked("CASCADE_TRY v_max_mps 0.1", "CASCADE_TRY_RECVD"));
  const ConfigReply trying = configGet(rig);
  EXPECT_NE(trying.fields.find("\"v_max_mps\":0.100000001"), std::string::npos);
  EXPECT_NE(trying.end.find("\"experiment\":true"), std::string::npos) << trying.end;
  EXPECT_NE(hashOf(trying), stored);
  ASSERT_TRUE(acked("CASCADE_SET float_length_m 0.8", "CASCADE_SET_RECVD"));
  rig.reboot();
  const ConfigReply after = configGet(rig);
  EXPECT_NE(after.fields.find("\"v_max_mps\":0.129999995"), std::string::npos) << "the try is gone";
  EXPECT_NE(after.fields.find("\"float_length_m\":0.800000012"), std::string::npos) << "the set stayed";
  EXPECT_NE(after.end.find("\"experiment\":false"), std::string::npos);
}

TEST_F(FloatProfileRig, OldKeysAreMigratedIntoTheFirstRecord) {
  rig.settings.put("company", "TEAM9", 5);
  rig.settings.put("controller", "pid", 3);
  struct {
    uint32_t magic = 0x50464C31;  // the old "profile" key's layout
    espa::MissionProfile p{2, 2.4f, 0.5f, 0.3f, 25.0f, 170.0f, 110.0f};
  } old;
  rig.settings.put("profile", &old, sizeof old);
  rig.boot();
  const ConfigReply got = configGet(rig);
  EXPECT_NE(got.end.find("\"source\":\"migrated\""), std::string::npos) << got.end;
  EXPECT_NE(got.fields.find("\"company\":\"TEAM9\""), std::string::npos);
  EXPECT_NE(got.fields.find("\"controller\":\"pid\""), std::string::npos);
  EXPECT_NE(got.fields.find("\"deep_bottom_m\":2.4000001"), std::string::npos) << got.fields;
  EXPECT_EQ(rig.settings.values.count("fp_a"), 1u) << "written as a v1 record";
  rig.reboot();
  const ConfigReply again = configGet(rig);
  EXPECT_NE(again.end.find("\"source\":\"stored\""), std::string::npos) << again.end;
  EXPECT_EQ(again.fields, got.fields);
}

TEST_F(FloatProfileRig, ARecordOfAnotherVersionIsRefusedWithItsReasonAndTheDefaultsFly) {
  uint8_t rec[espa::kProfileRecordBytes];
  const size_t n = ProfileStore::encode(withLength(0.8f), 3, 2, rec);
  rig.settings.put("fp_a", rec, n);
  rig.boot();
  const ConfigReply got = configGet(rig);
  EXPECT_NE(got.end.find("\"source\":\"refused:version 2"), std::string::npos) << got.end;
  EXPECT_NE(got.fields.find("\"float_length_m\":0.600000024"), std::string::npos) << "the defaults fly";
  bool said = false;
  for (const Reply& r : rig.all)
    said |= r.kind == ReplyKind::Log && r.text.rfind("float profile refused: version 2", 0) == 0;
  EXPECT_TRUE(said);
}

TEST_F(FloatProfileRig, ConfigSetChecksItsFieldAndConfigResetRestoresTheDefaults) {
  rig.boot();
  EXPECT_FALSE(acked("CONFIG_SET hull_diameter_m 3", "CONFIG_SET_RECVD"));
  EXPECT_FALSE(acked("CONFIG_SET deep_bottom_m 2", "CONFIG_SET_RECVD")) << "PROFILE_SET's field";
  EXPECT_FALSE(acked("CONFIG_SET bogus 2", "CONFIG_SET_RECVD"));
  bool named = false;
  for (const Reply& r : rig.all)
    named |= r.kind == ReplyKind::Error &&
             r.text.find("hull_diameter_m=3 out of range: valid 0.03..0.5") != std::string::npos;
  EXPECT_TRUE(named);
  const std::string defaults = hashOf(configGet(rig));
  ASSERT_TRUE(acked("CONFIG_SET float_length_m 0.8", "CONFIG_SET_RECVD"));
  EXPECT_NE(hashOf(configGet(rig)), defaults);
  ASSERT_TRUE(acked("CONFIG_RESET", "CONFIG_RESET_RECVD"));
  EXPECT_EQ(hashOf(configGet(rig)), defaults);
  rig.reboot();
  EXPECT_EQ(hashOf(configGet(rig)), defaults);
}

TEST_F(FloatProfileRig, AFloatLengthThatBreaksTheStoredMissionProfileIsRefusedBeforeTheAck) {
  rig.boot();
  // Shallow 0.4 m + 0.6 m float + 2 x 0.3 m tolerance is below 2.0 m; with a 1.1 m float it is not.
  ASSERT_TRUE(acked("PROFILE_SET 2 2.0 0.4 0.3 30 200 130", "PROFILE_SET_RECVD"));
  EXPECT_FALSE(acked("CASCADE_SET float_length_m 1.1", "CASCADE_SET_RECVD"));
  bool said = false;
  for (const Reply& r : rig.all)
    said |= r.kind == ReplyKind::Error && r.text.find("refused CASCADE_SET shallow band overlaps") == 0;
  EXPECT_TRUE(said);
  EXPECT_NE(configGet(rig).fields.find("\"float_length_m\":0.600000024"), std::string::npos);
}

}  // namespace
}  // namespace fs
