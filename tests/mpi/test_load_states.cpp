// LoadStateMap on loads made for the test: per-particle entries in an order of their own (not
// the particles'), a byte vector beside a marked one or alone, a vector of records. The whole
// state gathered from the ranks equals the whole load's; what cannot be mapped is refused.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/parallel/decompose.h"
#include "engine/parallel/load_states.h"
#include "tests/mpi/rank_fixture.h"

namespace brisance {
namespace {

using parallel::Comm;

struct Record {
  std::int32_t a;
  float b;
};

/// Every third particle, in descending id; per entry the last position seen (doubles), a flag
/// counter (bytes) and optionally a record; the work of a fake force as an exact sum.
class Shuffled : public Load {
 public:
  enum class Layout { marked_and_bytes, bytes_alone, records };
  Shuffled(const ParticleStore& p, Layout layout) : layout_(layout) {
    for (std::size_t i = p.size(); i-- > 0;)
      if (i % 3 == 0) particles_.push_back(static_cast<std::uint32_t>(i));
    last_.assign(particles_.size(), Vec3{});
    flags_.assign(particles_.size(), 0);
    records_.assign(particles_.size(), Record{0, 0});
  }
  void apply(double t_s, ParticleStore& p) override {
    ++calls_;
    for (std::size_t k = 0; k < particles_.size(); ++k) {
      const Vec3 x = p.position(particles_[k]);
      work_.add(t_s * x.x - last_[k].z);
      last_[k] = x;
      flags_[k] = static_cast<unsigned char>((flags_[k] + static_cast<unsigned>(std::fabs(x.x) * 1e5)) % 200);
      records_[k].a += static_cast<std::int32_t>(k);
    }
  }
  double work_J() const override { return work_.value(); }
  ExactSum work() const override { return work_; }
  void renumber(const ParticleRenumbering& r, const Model&) override {
    const std::vector<std::size_t> kept = r.apply(particles_);
    keep_entries(last_, kept);
    keep_entries(flags_, kept);
    keep_entries(records_, kept);
  }
  void save_state(StateWriter& out) const override {
    out.put(calls_);
    if (layout_ == Layout::marked_and_bytes) out.put(last_);
    out.put(flags_);
    if (layout_ == Layout::records) out.put(records_);
    out.put(work_);
  }
  void restore_state(StateReader& in) override {
    in.get(calls_);
    if (layout_ == Layout::marked_and_bytes) in.get(last_);
    in.get(flags_);
    if (layout_ == Layout::records) in.get(records_);
    in.get(work_);
  }

 private:
  Layout layout_;
  std::uint64_t calls_ = 0;
  std::vector<std::uint32_t> particles_;
  std::vector<Vec3> last_;
  std::vector<unsigned char> flags_;
  std::vector<Record> records_;
  ExactSum work_;
};

std::string state_of(const Load& l) {
  std::string s;
  StateWriter w(s);
  l.save_state(w);
  return s;
}

struct Split {
  test::JobSetup s = test::job_setup("quickstart.json", {});
  parallel::RankModel part;
  explicit Split(Comm& comm)
      : part(parallel::decompose(
            comm, s.model,
            parallel::HaloSettings::for_model(s.model, s.settings.neighbor_skin_m, s.settings.dt_s))) {}
};

TEST(LoadStates, EntriesInTheirOwnOrderGatherToTheWholeLoadsState) {
  Comm comm;
  Split sp(comm);
  // The whole load with some history, as a resumed run holds it; the rank's part of the same.
  Shuffled whole(sp.s.model.particles, Shuffled::Layout::marked_and_bytes);
  for (int k = 0; k < 3; ++k) whole.apply(1e-7 * k, sp.s.model.particles);
  Shuffled mine(sp.s.model.particles, Shuffled::Layout::marked_and_bytes);
  const parallel::LoadStateMap map(comm, mine, sp.part.global_to_local, sp.part.model);
  EXPECT_EQ(map.unmappable(), "");
  const std::string share = map.rank_share(state_of(whole));
  {
    StateReader r(share);
    mine.restore_state(r);
  }
  // One more application on each side: the gathered state is the whole load's, bit for bit.
  whole.apply(4e-7, sp.s.model.particles);
  mine.apply(4e-7, sp.part.model.particles);
  const std::string gathered = map.whole(comm, state_of(mine));
  if (comm.rank() == 0) {
    EXPECT_EQ(gathered, state_of(whole));
  }
  // The ranks' exact sums add up to the whole work.
  std::array<std::int64_t, ExactSum::kWords> words{};
  const ExactSum::Words w = mine.work().words();
  std::copy(w.begin(), w.end(), words.begin());
  comm.sum_in_place(words);
  ExactSum::Words total;
  std::copy(words.begin(), words.end(), total.begin());
  EXPECT_TRUE(ExactSum::from_words(total) == whole.work());
}

TEST(LoadStates, ByteEntriesWithNoMarkedPartnerRefuseCheckpointsButTheRunStarts) {
  Comm comm;
  Split sp(comm);
  Shuffled mine(sp.s.model.particles, Shuffled::Layout::bytes_alone);
  const parallel::LoadStateMap map(comm, mine, sp.part.global_to_local, sp.part.model);
  if (comm.size() > 1) {
    EXPECT_NE(map.unmappable().find("byte vector"), std::string::npos) << map.unmappable();
    EXPECT_THROW(map.whole(comm, state_of(mine)), RunError);
  }
  mine.apply(0, sp.part.model.particles);  // the load works on its part all the same
}

TEST(LoadStates, RecordsNoMarkerFollowsAreRefused) {
  Comm comm;
  Split sp(comm);
  Shuffled mine(sp.s.model.particles, Shuffled::Layout::records);
  const parallel::LoadStateMap map(comm, mine, sp.part.global_to_local, sp.part.model);
  EXPECT_NE(map.unmappable().find("records"), std::string::npos) << map.unmappable();
  EXPECT_THROW(map.rank_share(state_of(mine)), RunError);
}

}  // namespace
}  // namespace brisance
