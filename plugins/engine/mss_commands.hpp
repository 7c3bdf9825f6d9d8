// MSS engine: pmpd~'s message set as commands on a Network (the UGens' unit commands).
//
// Arguments arrive as floats, exactly as pmpd~ takes them (docs/pmpd-behaviour.md
// §arguments): missing arguments are 0 (or the documented default), extra ones are
// ignored. A command with a bad argument (index out of range, non-finite value, axis the model lacks, full
// capacity) changes nothing and returns false with a message and its Refusal. Commands that
// create or restructure list what they made or changed (Changes), which the host replies
// (/mss_done, /mss_refused: see kDoneReply). These tables, with mss_model_format.hpp's, are
// the one description of the protocol: mss_protocol_sclang.cpp prints sclang's MSSProtocol
// from them (tests: engine test_protocol.cpp, ctest protocol.generated).
#pragma once

#include "mss_model_format.hpp"
#include "mss_outputs.hpp"
#include "mss_queries.hpp"

#include <cmath>
#include <cstring>

namespace mss {

enum class Op {
    Mass,
    Link,
    NLLink,
    InPos,
    InForce,
    OutPos,
    OutSpeed,
    OutSpeedNorm,
    Pos,
    Force,
    ForceAll,
    SetK,
    SetD,
    SetL,
    SetLCurrent,
    SetM,
    SetDEnv,
    SetDEnvOffset,
    SetNLK,
    SetNLKPow,
    SetNLD,
    SetNLL,
    SetNLLMin,
    SetNLLMax,
    SetNLLCurrent,
    Min,
    Max,
    MinAll, // `min` / `max` with one value per axis
    MaxAll,
    Reset,
    // MSS extensions: nonlinear-law links (xlinks, mss_laws.hpp), link life, mass level
    TabLink,
    PmpdLink,
    TLink,
    Hinge,
    SetX, // one xlink field, chosen by the command's `field` (XField)
    SetXLCurrent,
    SetActive,
    SetInactive,
    SetEnd1,
    SetEnd2,
    SetEnd,
    SetBreak,
    SetSpeedLimit,
    SetOverdamp,
    Gravity,
    MassMin, // a mass's own bounds (one value per axis; missing axes keep theirs)
    MassMax,
    Interact, // a one-shot interactor; axis: its mss::InterKind
    SetInter,
    // queries, answered with a Reply (pmpd's tests, closestMass, grabMass, statistics)
    ClosestMass,
    GrabMass,
    TestMass,
    TestLink, // TestMass, TestLink: axis = how the passing set is reported (TestReport)
    Stat, // axis: which statistic (QueryStat)
    ClosestMassN,
    MassInfo,
    LinkInfo,
    // pmpd's control objects' state setters (axis: the axis, -1: one value per axis)
    SetPosState, // position := v, velocity and force on that axis := 0 (pmpd's setPos)
    AddPos,      // position += v
    SetSpeed,    // velocity := v
    SetForce,    // force accumulator := v
    SetFixed,    // the mass stops (it keeps its M, as -M), its velocity and force are kept
    SetMobile,   // a fixed mass moves again with its M (M 0: 1, as pmpd's control masses)
    // pmpd's control objects' structure (pmpd*_core.c, pmpd*_set.c)
    DelMass,         // removes a mass and its links; later indices move down (kRecordRemoved)
    DelLink,         // removes an xlink; later indices move down (kRecordRemoved)
    AddL,            // an xlink's L0 += v, or += its current length (pmpd's addL)
    SetPosSpherical, // 3D: setPos from r, theta, phi (pmpd3d's polar axis is X)
    // pmpd's control objects' outputs (mss_outputs.hpp; axis: out::code of quantity,
    // component and form): Output answers (lists, records, statistics, counts, massDistance),
    // OutputTable writes a Buffer at the end of the step, Test*Table a test's flags
    Output,
    OutputTable,
    TestMassTable,
    TestLinkTable
};

// pmpd's test variants: the same conditions, the passing set reported as the indices
// (testMass: tag count idx...), one flag per element (testMassL: tag 0/1...), one
// element's flag (testMassN tag idx cond...: tag idx 0/1), or the count (testMassNumber).
enum class TestReport { Indices, Flags, One, Number };

enum class QueryStat { PosMean, PosStd, SpeedMean, SpeedStd, ForceMean, ForceStd, LinkLengthMean, LinkLengthStd };

// The xlink field a SetX command writes.
// What Op::SetX sets on an xlink. Scale, KCubic and KMax: law parameters (LawParam) that
// only some laws have; KTab and DTab: pmpd's K_L and D_L, which only table links read.
enum class XField { K, D, Pow, L, LMin, LMax, Morph, KTab, DTab, DOffset, FMax, Creep, Plastic, Scale, KCubic, KMax };

struct CommandSpec {
    const char* name;
    Op op;
    int axis; // -1: not axis-specific; SetX: the XField; Output*: the out::code
    const char* reply = nullptr; // Output: its node reply's path
};

// What a command's first argument addresses (MSSController expands a group name of that
// kind into one command per element; the names are MSSModel's group kinds).
enum class Target : int { None = 0, Masses, Links, NLLinks, XLinks, Interactors, Count };
inline constexpr const char* kTargetNames[] = { "none", "masses", "links", "nlLinks", "xLinks", "interactors" };

// What a command does. Create and Restructure commands answer with a done reply per
// element they made or changed (the server's record of it: MSSController keeps its model
// from these); every refused command answers with a refused reply (its Refusal); queries
// answer /mss_<name>.
enum class Role : int { Set = 0, Create, Restructure, Query, Count };
inline constexpr const char* kRoleNames[] = { "set", "create", "restructure", "query" };

// Why a command was refused (the refused reply's code).
// busy: a query that came while the answer to an earlier one still went out (the UGen
// sends a long answer from its one answer storage over several periods: MSS.cpp).
enum class Refusal : int { BadArgument = 0, NoElement, Capacity, NotInDimension, NoModel, TooLarge, Busy, Count };
inline constexpr const char* kRefusalNames[] = { "badArgument", "noElement", "capacity", "notInDimension", "noModel",
                                                 "tooLarge", "busy" };
// The node replies of the structure protocol (kDoneReply, kRefusedReply, kDroppedReply):
// mss_reply.hpp.
constexpr int kRecordAll = -1;
// A done reply's record for a deletion (delMass, delLink): the element of the command's
// kind at index was removed by the server's rule (its links with it; the later ones moved
// down); the reply carries no values. MSSController's model applies the same rule.
constexpr int kRecordRemoved = -2;
static_assert(kMaxStateReplyFloats == 3 + format::kXLinkSize, "a done reply: command, record, index, an xlink's record");

constexpr Target targetOf(Op op) {
    switch (op) {
    case Op::Pos:
    case Op::Force:
    case Op::SetM:
    case Op::SetDEnv:
    case Op::SetDEnvOffset:
    case Op::SetSpeedLimit:
    case Op::SetOverdamp:
    case Op::MassMin:
    case Op::MassMax:
    case Op::SetPosState:
    case Op::AddPos:
    case Op::SetSpeed:
    case Op::SetForce:
    case Op::SetFixed:
    case Op::SetMobile:
    case Op::DelMass:
    case Op::SetPosSpherical:
    case Op::Interact: return Target::Masses;
    case Op::SetK:
    case Op::SetD:
    case Op::SetL:
    case Op::SetLCurrent: return Target::Links;
    case Op::SetNLK:
    case Op::SetNLKPow:
    case Op::SetNLD:
    case Op::SetNLL:
    case Op::SetNLLMin:
    case Op::SetNLLMax:
    case Op::SetNLLCurrent: return Target::NLLinks;
    case Op::SetX:
    case Op::SetXLCurrent:
    case Op::SetActive:
    case Op::SetInactive:
    case Op::SetEnd1:
    case Op::SetEnd2:
    case Op::SetEnd:
    case Op::DelLink:
    case Op::AddL:
    case Op::SetBreak: return Target::XLinks;
    case Op::SetInter: return Target::Interactors;
    default: return Target::None;
    }
}

constexpr Role roleOf(Op op) {
    switch (op) {
    case Op::Mass:
    case Op::Link:
    case Op::NLLink:
    case Op::InPos:
    case Op::InForce:
    case Op::OutPos:
    case Op::OutSpeed:
    case Op::OutSpeedNorm:
    case Op::TabLink:
    case Op::PmpdLink:
    case Op::TLink:
    case Op::Hinge: return Role::Create;
    // these compute from the server's state (rest lengths from the current ones) or rewire
    case Op::Reset:
    case Op::SetLCurrent:
    case Op::SetNLLCurrent:
    case Op::SetXLCurrent:
    case Op::SetEnd1:
    case Op::SetEnd2:
    case Op::SetEnd:
    case Op::DelMass:
    case Op::DelLink:
    case Op::AddL: return Role::Restructure;
    case Op::ClosestMass:
    case Op::GrabMass:
    case Op::TestMass:
    case Op::TestLink:
    case Op::Stat:
    case Op::ClosestMassN:
    case Op::MassInfo:
    case Op::LinkInfo:
    case Op::Output: return Role::Query;
    default: return Role::Set;
    }
}

// What a test query tests (its conditions' codes: kMassTestNames or kLinkTestNames).
constexpr Target testsOf(Op op) {
    return op == Op::TestMass || op == Op::TestMassTable ? Target::Masses
        : op == Op::TestLink || op == Op::TestLinkTable  ? Target::XLinks
                                                         : Target::None;
}

// pmpd's test keywords, by code (mss::MassTest, mss::LinkTest; the axis forms in X, Y, Z
// order), and the other spellings pmpd accepts.
inline constexpr const char* kMassTestNames[] = {
    "mobile",     "posXSup",    "posXInf",    "posYSup",   "posYInf",   "posZSup",     "posZInf",     "speedXSup",
    "speedXInf",  "speedYSup",  "speedYInf",  "speedZSup", "speedZInf", "speedSup",    "speedInf",    "forceXSup",
    "forceXInf",  "forceYSup",  "forceYInf",  "forceZSup", "forceZInf", "forceSup",    "forceInf",    "massSup",
    "massInf",    "distanceSup", "distanceInf", "nbLinkSup", "nbLinkInf", "nbLinkEqual", "numSup", "numInf"
};
struct TestAlias {
    const char* name;
    MassTest code;
};
inline constexpr TestAlias kMassTestAliases[] = { { "distanceCircleSup", MassTest::DistanceSup },
                                                  { "distanceCircleInf", MassTest::DistanceInf } };
inline constexpr const char* kLinkTestNames[] = { "active",      "lengthSup", "lengthInf", "forceSup",
                                                  "forceInf",    "connectedTo", "numSup",  "numInf" };
static_assert(sizeof(kMassTestNames) / sizeof(kMassTestNames[0]) == std::size_t(MassTest::Count)
                  && sizeof(kLinkTestNames) / sizeof(kLinkTestNames[0]) == std::size_t(LinkTest::Count)
                  && sizeof(kTargetNames) / sizeof(kTargetNames[0]) == std::size_t(Target::Count)
                  && sizeof(kRoleNames) / sizeof(kRoleNames[0]) == std::size_t(Role::Count)
                  && sizeof(kRefusalNames) / sizeof(kRefusalNames[0]) == std::size_t(Refusal::Count),
              "one name per code");

// The elements a command made or changed, for its done replies (in order).
struct Changes {
    static constexpr int kMax = 72; // tabLink: up to 64 K tables, a D table, its xlink
    struct Item {
        int record; // mss::format::Record, or kRecordAll
        int index;
    };
    Item items[kMax];
    int count = 0;
    // A binding's record as given (the network keeps bindings sorted, not by index).
    float binding[format::kInSize > format::kOutSize ? format::kInSize : format::kOutSize];
    void add(int record, int index) {
        if (count < kMax)
            items[count++] = { record, index };
    }
};

// The most structure-protocol replies one command can send: its done replies (at most
// Changes::kMax: tabLink's and iMatrix's tables, then its xlink), or one refused reply.
// The unit runs a command only when its reply queue has room for this many
// (MessageBudget::admit); engine test Protocol.* checks every command against it.
constexpr int maxStateReplies(Op op) { return op == Op::TabLink || op == Op::Interact ? Changes::kMax : 1; }

// A row of pmpd's control outputs (mss_outputs.hpp): answered under /mss_<name>, or
// written into a table.
#define MSS_OUTPUT(name, q, c, f) { name, Op::Output, out::code(out::Qty::q, out::Comp::c, out::Form::f), "/mss_" name }
#define MSS_TABLE_OUTPUT(name, q, c) { name, Op::OutputTable, out::code(out::Qty::q, out::Comp::c, out::Form::Table) }

// Every command name the UGens answer to. `outSpeed` means the X speed in 1D and the
// speed norm in 2D/3D, as in pmpd~ and pmpd2d~/pmpd3d~.
inline constexpr CommandSpec kCommands[] = {
    { "mass", Op::Mass, -1 },
    { "link", Op::Link, -1 },
    { "NLlink", Op::NLLink, -1 },
    { "inPos", Op::InPos, 0 },
    { "inPosX", Op::InPos, 0 },
    { "inPosY", Op::InPos, 1 },
    { "inPosZ", Op::InPos, 2 },
    { "inForce", Op::InForce, 0 },
    { "inForceX", Op::InForce, 0 },
    { "inForceY", Op::InForce, 1 },
    { "inForceZ", Op::InForce, 2 },
    { "outPos", Op::OutPos, 0 },
    { "outPosX", Op::OutPos, 0 },
    { "outPosY", Op::OutPos, 1 },
    { "outPosZ", Op::OutPos, 2 },
    { "outSpeed", Op::OutSpeedNorm, -1 },
    { "outSpeedX", Op::OutSpeed, 0 },
    { "outSpeedY", Op::OutSpeed, 1 },
    { "outSpeedZ", Op::OutSpeed, 2 },
    { "pos", Op::Pos, 0 },
    { "posX", Op::Pos, 0 },
    { "posY", Op::Pos, 1 },
    { "posZ", Op::Pos, 2 },
    { "force", Op::Force, 0 },
    { "forceX", Op::Force, 0 },
    { "forceY", Op::Force, 1 },
    { "forceZ", Op::Force, 2 },
    { "float", Op::ForceAll, -1 },
    { "setK", Op::SetK, -1 },
    { "setD", Op::SetD, -1 },
    { "setL", Op::SetL, -1 },
    { "setLCurrent", Op::SetLCurrent, -1 },
    { "setM", Op::SetM, -1 },
    { "setDEnv", Op::SetDEnv, -1 },
    { "setDEnvOffset", Op::SetDEnvOffset, -1 },
    { "setNLK", Op::SetNLK, -1 },
    { "setNLKPow", Op::SetNLKPow, -1 },
    { "setNLD", Op::SetNLD, -1 },
    { "setNLL", Op::SetNLL, -1 },
    { "setNLLMin", Op::SetNLLMin, -1 },
    { "setNLLMax", Op::SetNLLMax, -1 },
    { "setNLLCurrent", Op::SetNLLCurrent, -1 },
    { "min", Op::MinAll, -1 },
    { "max", Op::MaxAll, -1 },
    { "minX", Op::Min, 0 },
    { "maxX", Op::Max, 0 },
    { "minY", Op::Min, 1 },
    { "maxY", Op::Max, 1 },
    { "minZ", Op::Min, 2 },
    { "maxZ", Op::Max, 2 },
    { "reset", Op::Reset, -1 },
    { "tabLink", Op::TabLink, -1 },
    { "pmpdLink", Op::PmpdLink, -1 },
    { "tLink", Op::TLink, -1 },
    { "hinge", Op::Hinge, -1 },
    { "setXK", Op::SetX, int(XField::K) },
    { "setXD", Op::SetX, int(XField::D) },
    { "setXPow", Op::SetX, int(XField::Pow) },
    { "setXL", Op::SetX, int(XField::L) },
    { "setXLMin", Op::SetX, int(XField::LMin) },
    { "setXLMax", Op::SetX, int(XField::LMax) },
    { "setMorph", Op::SetX, int(XField::Morph) },
    { "setLKTab", Op::SetX, int(XField::KTab) },
    { "setLDTab", Op::SetX, int(XField::DTab) },
    { "setDOffset", Op::SetX, int(XField::DOffset) },
    { "setFMax", Op::SetX, int(XField::FMax) },
    { "setCreep", Op::SetX, int(XField::Creep) },
    { "setPlastic", Op::SetX, int(XField::Plastic) },
    { "setXLCurrent", Op::SetXLCurrent, -1 },
    { "setActive", Op::SetActive, -1 },
    { "setInactive", Op::SetInactive, -1 },
    { "setEnd1", Op::SetEnd1, -1 },
    { "setEnd2", Op::SetEnd2, -1 },
    { "setEnd", Op::SetEnd, -1 },
    { "setBreak", Op::SetBreak, -1 },
    { "setSpeedLimit", Op::SetSpeedLimit, -1 },
    { "setOverdamp", Op::SetOverdamp, -1 },
    { "gravity", Op::Gravity, -1 },
    { "iAmbient", Op::Interact, int(InterKind::Ambient) },
    { "iCircle", Op::Interact, int(InterKind::Circle) },
    { "iLine", Op::Interact, int(InterKind::Line) },
    { "iSeg", Op::Interact, int(InterKind::Segment) },
    { "iSphere", Op::Interact, int(InterKind::Sphere) },
    { "iPlane", Op::Interact, int(InterKind::Plane) },
    { "iCylinder", Op::Interact, int(InterKind::Cylinder) },
    { "iMatrix", Op::Interact, int(InterKind::Matrix) },
    { "setInter", Op::SetInter, -1 },
    { "closestMass", Op::ClosestMass, -1 },
    { "grabMass", Op::GrabMass, -1 },
    { "testMass", Op::TestMass, int(TestReport::Indices) },
    { "testLink", Op::TestLink, int(TestReport::Indices) },
    { "massPosMean", Op::Stat, int(QueryStat::PosMean) },
    { "massPosStd", Op::Stat, int(QueryStat::PosStd) },
    { "massSpeedMean", Op::Stat, int(QueryStat::SpeedMean) },
    { "massSpeedStd", Op::Stat, int(QueryStat::SpeedStd) },
    { "massForceMean", Op::Stat, int(QueryStat::ForceMean) },
    { "massForceStd", Op::Stat, int(QueryStat::ForceStd) },
    { "linkLengthMean", Op::Stat, int(QueryStat::LinkLengthMean) },
    { "linkLengthStd", Op::Stat, int(QueryStat::LinkLengthStd) },
    { "massMin", Op::MassMin, -1 },
    { "massMax", Op::MassMax, -1 },
    // appended (the fuzz corpus names commands by their index here)
    { "testMassL", Op::TestMass, int(TestReport::Flags) },
    { "testMassN", Op::TestMass, int(TestReport::One) },
    { "testMassNumber", Op::TestMass, int(TestReport::Number) },
    { "testLinkL", Op::TestLink, int(TestReport::Flags) },
    { "testLinkN", Op::TestLink, int(TestReport::One) },
    { "testLinkNumber", Op::TestLink, int(TestReport::Number) },
    { "closestMassN", Op::ClosestMassN, -1 },
    { "massInfo", Op::MassInfo, -1 },
    { "linkInfo", Op::LinkInfo, -1 },
    // pmpd's control objects' state setters (pmpd_set.c, pmpd_various.c and the 2D/3D
    // files): setPos and setPosX.. zero the velocity and force they set the position of;
    // the forms without an axis take one value per axis. setPow is setXPow; Xmin .. Zmax
    // are pmpd's old spellings of minX .. maxZ.
    { "setPos", Op::SetPosState, -1 },
    { "setPosX", Op::SetPosState, 0 },
    { "setPosY", Op::SetPosState, 1 },
    { "setPosZ", Op::SetPosState, 2 },
    { "addPos", Op::AddPos, -1 },
    { "addPosX", Op::AddPos, 0 },
    { "addPosY", Op::AddPos, 1 },
    { "addPosZ", Op::AddPos, 2 },
    { "setSpeed", Op::SetSpeed, -1 },
    { "setSpeedX", Op::SetSpeed, 0 },
    { "setSpeedY", Op::SetSpeed, 1 },
    { "setSpeedZ", Op::SetSpeed, 2 },
    { "setForce", Op::SetForce, -1 },
    { "setForceX", Op::SetForce, 0 },
    { "setForceY", Op::SetForce, 1 },
    { "setForceZ", Op::SetForce, 2 },
    { "setFixed", Op::SetFixed, -1 },
    { "setMobile", Op::SetMobile, -1 },
    { "setPow", Op::SetX, int(XField::Pow) },
    { "Xmin", Op::Min, 0 },
    { "Xmax", Op::Max, 0 },
    { "Ymin", Op::Min, 1 },
    { "Ymax", Op::Max, 1 },
    { "Zmin", Op::Min, 2 },
    { "Zmax", Op::Max, 2 },
    // pmpd's control objects' structure (ctl-struct): delMass mass, delLink xlink (the
    // language expands an Id into one command per element, last first), addL xlink [v],
    // setPosSpherical mass r theta phi (3D). setMassId and setLinkId are the language's
    // (the server knows no Ids).
    { "delMass", Op::DelMass, -1 },
    { "delLink", Op::DelLink, -1 },
    { "addL", Op::AddL, -1 },
    { "setPosSpherical", Op::SetPosSpherical, -1 },
    // pmpd's control objects' outputs (pmpd_get.c, pmpd_list.c, pmpd_tab.c, pmpd_stat.c,
    // pmpd_test.c, pmpd_various.c and the 2D/3D files), one row each: quantity, component,
    // form (mss_outputs.hpp). The L forms answer lists, the T forms write a Buffer at the
    // end of the step (buffer [selection]); the plural spellings are pmpd's older names,
    // answered under their own selector as pmpd does. get and infosL are MSSController's
    // (they read these replies).
    MSS_OUTPUT("linkEnd", LinkEnd, Vec, Record),
    MSS_TABLE_OUTPUT("linkEnd1T", LinkEnd1, Vec),
    MSS_TABLE_OUTPUT("linkEnd1XT", LinkEnd1, X),
    MSS_TABLE_OUTPUT("linkEnd1YT", LinkEnd1, Y),
    MSS_TABLE_OUTPUT("linkEnd1ZT", LinkEnd1, Z),
    MSS_TABLE_OUTPUT("linkEnd2T", LinkEnd2, Vec),
    MSS_TABLE_OUTPUT("linkEnd2XT", LinkEnd2, X),
    MSS_TABLE_OUTPUT("linkEnd2YT", LinkEnd2, Y),
    MSS_TABLE_OUTPUT("linkEnd2ZT", LinkEnd2, Z),
    MSS_TABLE_OUTPUT("linkEndForceNorm", LinkForceNorm, Vec),
    MSS_TABLE_OUTPUT("linkEndT", LinkEnd, Vec),
    MSS_TABLE_OUTPUT("linkEndXT", LinkEnd, X),
    MSS_TABLE_OUTPUT("linkEndYT", LinkEnd, Y),
    MSS_TABLE_OUTPUT("linkEndZT", LinkEnd, Z),
    MSS_OUTPUT("linkLength", LinkDeltaRev, VecNorm, Record),
    MSS_OUTPUT("linkLengthL", LinkDelta, Vec, List),
    MSS_OUTPUT("linkLengthNormL", LinkDelta, Norm, List),
    MSS_TABLE_OUTPUT("linkLengthNormT", LinkDelta, Norm),
    MSS_OUTPUT("linkLengthSpeedL", LinkDeltaSpeed, Vec, List),
    MSS_OUTPUT("linkLengthSpeedMean", LinkDeltaSpeed, VecNorm, Mean),
    MSS_OUTPUT("linkLengthSpeedNormL", LinkDeltaSpeed, Norm, List),
    MSS_TABLE_OUTPUT("linkLengthSpeedNormT", LinkDeltaSpeed, Norm),
    MSS_OUTPUT("linkLengthSpeedStd", LinkDeltaSpeed, VecNorm, Std),
    MSS_TABLE_OUTPUT("linkLengthSpeedT", LinkDeltaSpeed, Vec),
    MSS_OUTPUT("linkLengthSpeedXL", LinkDeltaSpeed, X, List),
    MSS_TABLE_OUTPUT("linkLengthSpeedXT", LinkDeltaSpeed, X),
    MSS_OUTPUT("linkLengthSpeedYL", LinkDeltaSpeed, Y, List),
    MSS_TABLE_OUTPUT("linkLengthSpeedYT", LinkDeltaSpeed, Y),
    MSS_OUTPUT("linkLengthSpeedZL", LinkDeltaSpeed, Z, List),
    MSS_TABLE_OUTPUT("linkLengthSpeedZT", LinkDeltaSpeed, Z),
    MSS_TABLE_OUTPUT("linkLengthT", LinkDelta, Vec),
    MSS_OUTPUT("linkLengthXL", LinkDelta, X, List),
    MSS_TABLE_OUTPUT("linkLengthXT", LinkDelta, X),
    MSS_OUTPUT("linkLengthYL", LinkDelta, Y, List),
    MSS_TABLE_OUTPUT("linkLengthYT", LinkDelta, Y),
    MSS_OUTPUT("linkLengthZL", LinkDelta, Z, List),
    MSS_TABLE_OUTPUT("linkLengthZT", LinkDelta, Z),
    MSS_OUTPUT("linkNumber", LinkMid, Vec, Number),
    MSS_OUTPUT("linkPos", LinkMid, Vec, Record),
    MSS_OUTPUT("linkPosL", LinkMid, Vec, List),
    MSS_OUTPUT("linkPosMean", LinkMid, VecNorm, Mean),
    MSS_OUTPUT("linkPosNormL", LinkMid, Norm, List),
    MSS_TABLE_OUTPUT("linkPosNormT", LinkMid, Norm),
    MSS_OUTPUT("linkPosSpeedL", LinkMidSpeed, Vec, List),
    MSS_OUTPUT("linkPosSpeedMean", LinkMidSpeed, VecNorm, Mean),
    MSS_OUTPUT("linkPosSpeedNormL", LinkMidSpeed, Norm, List),
    MSS_TABLE_OUTPUT("linkPosSpeedNormT", LinkMidSpeed, Norm),
    MSS_OUTPUT("linkPosSpeedStd", LinkMidSpeed, VecNorm, Std),
    MSS_TABLE_OUTPUT("linkPosSpeedT", LinkMidSpeed, Vec),
    MSS_OUTPUT("linkPosSpeedXL", LinkMidSpeed, X, List),
    MSS_TABLE_OUTPUT("linkPosSpeedXT", LinkMidSpeed, X),
    MSS_OUTPUT("linkPosSpeedYL", LinkMidSpeed, Y, List),
    MSS_TABLE_OUTPUT("linkPosSpeedYT", LinkMidSpeed, Y),
    MSS_OUTPUT("linkPosSpeedZL", LinkMidSpeed, Z, List),
    MSS_TABLE_OUTPUT("linkPosSpeedZT", LinkMidSpeed, Z),
    MSS_OUTPUT("linkPosStd", LinkMid, VecNorm, Std),
    MSS_TABLE_OUTPUT("linkPosT", LinkMid, Vec),
    MSS_OUTPUT("linkPosXL", LinkMid, X, List),
    MSS_TABLE_OUTPUT("linkPosXT", LinkMid, X),
    MSS_OUTPUT("linkPosYL", LinkMid, Y, List),
    MSS_TABLE_OUTPUT("linkPosYT", LinkMid, Y),
    MSS_OUTPUT("linkPosZL", LinkMid, Z, List),
    MSS_TABLE_OUTPUT("linkPosZT", LinkMid, Z),
    MSS_TABLE_OUTPUT("linksEndT", LinkEnd, Vec),
    MSS_OUTPUT("linksLengthL", LinkDelta, Vec, List),
    MSS_OUTPUT("linksLengthNormL", LinkDelta, Norm, List),
    MSS_TABLE_OUTPUT("linksLengthNormT", LinkDelta, Norm),
    MSS_OUTPUT("linksLengthSpeedL", LinkDeltaSpeed, Vec, List),
    MSS_OUTPUT("linksLengthSpeedNormL", LinkDeltaSpeed, Norm, List),
    MSS_TABLE_OUTPUT("linksLengthSpeedNormT", LinkDeltaSpeed, Norm),
    MSS_TABLE_OUTPUT("linksLengthSpeedT", LinkDeltaSpeed, Vec),
    MSS_OUTPUT("linksLengthSpeedXL", LinkDeltaSpeed, X, List),
    MSS_TABLE_OUTPUT("linksLengthSpeedXT", LinkDeltaSpeed, X),
    MSS_OUTPUT("linksLengthSpeedYL", LinkDeltaSpeed, Y, List),
    MSS_TABLE_OUTPUT("linksLengthSpeedYT", LinkDeltaSpeed, Y),
    MSS_OUTPUT("linksLengthSpeedZL", LinkDeltaSpeed, Z, List),
    MSS_TABLE_OUTPUT("linksLengthSpeedZT", LinkDeltaSpeed, Z),
    MSS_TABLE_OUTPUT("linksLengthT", LinkDelta, Vec),
    MSS_OUTPUT("linksLengthXL", LinkDelta, X, List),
    MSS_TABLE_OUTPUT("linksLengthXT", LinkDelta, X),
    MSS_OUTPUT("linksLengthYL", LinkDelta, Y, List),
    MSS_TABLE_OUTPUT("linksLengthYT", LinkDelta, Y),
    MSS_OUTPUT("linksLengthZL", LinkDelta, Z, List),
    MSS_TABLE_OUTPUT("linksLengthZT", LinkDelta, Z),
    MSS_OUTPUT("linksPosL", LinkMid, Vec, List),
    MSS_OUTPUT("linksPosNormL", LinkMid, Norm, List),
    MSS_TABLE_OUTPUT("linksPosNormT", LinkMid, Norm),
    MSS_OUTPUT("linksPosSpeedL", LinkMidSpeed, Vec, List),
    MSS_OUTPUT("linksPosSpeedNormL", LinkMidSpeed, Norm, List),
    MSS_TABLE_OUTPUT("linksPosSpeedNormT", LinkMidSpeed, Norm),
    MSS_TABLE_OUTPUT("linksPosSpeedT", LinkMidSpeed, Vec),
    MSS_OUTPUT("linksPosSpeedXL", LinkMidSpeed, X, List),
    MSS_TABLE_OUTPUT("linksPosSpeedXT", LinkMidSpeed, X),
    MSS_OUTPUT("linksPosSpeedYL", LinkMidSpeed, Y, List),
    MSS_TABLE_OUTPUT("linksPosSpeedYT", LinkMidSpeed, Y),
    MSS_OUTPUT("linksPosSpeedZL", LinkMidSpeed, Z, List),
    MSS_TABLE_OUTPUT("linksPosSpeedZT", LinkMidSpeed, Z),
    MSS_TABLE_OUTPUT("linksPosT", LinkMid, Vec),
    MSS_OUTPUT("linksPosXL", LinkMid, X, List),
    MSS_TABLE_OUTPUT("linksPosXT", LinkMid, X),
    MSS_OUTPUT("linksPosYL", LinkMid, Y, List),
    MSS_TABLE_OUTPUT("linksPosYT", LinkMid, Y),
    MSS_OUTPUT("linksPosZL", LinkMid, Z, List),
    MSS_TABLE_OUTPUT("linksPosZT", LinkMid, Z),
    MSS_OUTPUT("massDistance", MassPos, Vec, Distance),
    MSS_OUTPUT("massesForcesL", MassForce, Vec, List),
    MSS_OUTPUT("massesForcesMean", MassForce, VecNorm, Mean),
    MSS_OUTPUT("massesForcesNormL", MassForce, Norm, List),
    MSS_TABLE_OUTPUT("massesForcesNormT", MassForce, Norm),
    MSS_OUTPUT("massesForcesStd", MassForce, VecNorm, Std),
    MSS_TABLE_OUTPUT("massesForcesT", MassForce, Vec),
    MSS_OUTPUT("massesForcesXL", MassForce, X, List),
    MSS_TABLE_OUTPUT("massesForcesXT", MassForce, X),
    MSS_OUTPUT("massesForcesYL", MassForce, Y, List),
    MSS_TABLE_OUTPUT("massesForcesYT", MassForce, Y),
    MSS_OUTPUT("massesForcesZL", MassForce, Z, List),
    MSS_TABLE_OUTPUT("massesForcesZT", MassForce, Z),
    MSS_OUTPUT("massesForecesMean", MassForce, VecNorm, Mean),
    MSS_OUTPUT("massesPosL", MassPos, Vec, List),
    MSS_OUTPUT("massesPosMean", MassPos, VecNorm, Mean),
    MSS_OUTPUT("massesPosNormL", MassPos, Norm, List),
    MSS_TABLE_OUTPUT("massesPosNormT", MassPos, Norm),
    MSS_OUTPUT("massesPosStd", MassPos, VecNorm, Std),
    MSS_TABLE_OUTPUT("massesPosT", MassPos, Vec),
    MSS_OUTPUT("massesPosXL", MassPos, X, List),
    MSS_TABLE_OUTPUT("massesPosXT", MassPos, X),
    MSS_OUTPUT("massesPosYL", MassPos, Y, List),
    MSS_TABLE_OUTPUT("massesPosYT", MassPos, Y),
    MSS_OUTPUT("massesPosZL", MassPos, Z, List),
    MSS_TABLE_OUTPUT("massesPosZT", MassPos, Z),
    MSS_OUTPUT("massesSpeedsL", MassSpeed, Vec, List),
    MSS_OUTPUT("massesSpeedsMean", MassSpeed, VecNorm, Mean),
    MSS_OUTPUT("massesSpeedsNormL", MassSpeed, Norm, List),
    MSS_TABLE_OUTPUT("massesSpeedsNormT", MassSpeed, Norm),
    MSS_OUTPUT("massesSpeedsStd", MassSpeed, VecNorm, Std),
    MSS_TABLE_OUTPUT("massesSpeedsT", MassSpeed, Vec),
    MSS_OUTPUT("massesSpeedsXL", MassSpeed, X, List),
    MSS_TABLE_OUTPUT("massesSpeedsXT", MassSpeed, X),
    MSS_OUTPUT("massesSpeedsYL", MassSpeed, Y, List),
    MSS_TABLE_OUTPUT("massesSpeedsYT", MassSpeed, Y),
    MSS_OUTPUT("massesSpeedsZL", MassSpeed, Z, List),
    MSS_TABLE_OUTPUT("massesSpeedsZT", MassSpeed, Z),
    MSS_OUTPUT("massForce", MassForce, Vec, Record),
    MSS_OUTPUT("massForceL", MassForce, Vec, List),
    MSS_OUTPUT("massForceNormL", MassForce, Norm, List),
    MSS_TABLE_OUTPUT("massForceNormT", MassForce, Norm),
    MSS_TABLE_OUTPUT("massForceT", MassForce, Vec),
    MSS_OUTPUT("massForceXL", MassForce, X, List),
    MSS_TABLE_OUTPUT("massForceXT", MassForce, X),
    MSS_OUTPUT("massForceYL", MassForce, Y, List),
    MSS_TABLE_OUTPUT("massForceYT", MassForce, Y),
    MSS_OUTPUT("massForceZL", MassForce, Z, List),
    MSS_TABLE_OUTPUT("massForceZT", MassForce, Z),
    MSS_OUTPUT("massNumber", MassPos, Vec, Number),
    MSS_OUTPUT("massPos", MassPos, Vec, Record),
    MSS_OUTPUT("massPosL", MassPos, Vec, List),
    MSS_OUTPUT("massPosNormL", MassPos, Norm, List),
    MSS_TABLE_OUTPUT("massPosNormT", MassPos, Norm),
    MSS_TABLE_OUTPUT("massPosSphericalT", MassPos, Spherical),
    MSS_TABLE_OUTPUT("massPosT", MassPos, Vec),
    MSS_OUTPUT("massPosXL", MassPos, X, List),
    MSS_TABLE_OUTPUT("massPosXT", MassPos, X),
    MSS_OUTPUT("massPosYL", MassPos, Y, List),
    MSS_TABLE_OUTPUT("massPosYT", MassPos, Y),
    MSS_OUTPUT("massPosZL", MassPos, Z, List),
    MSS_TABLE_OUTPUT("massPosZT", MassPos, Z),
    MSS_OUTPUT("massSpeed", MassSpeed, Vec, Record),
    MSS_OUTPUT("massSpeedL", MassSpeed, Vec, List),
    MSS_OUTPUT("massSpeedNormL", MassSpeed, Norm, List),
    MSS_TABLE_OUTPUT("massSpeedNormT", MassSpeed, Norm),
    MSS_TABLE_OUTPUT("massSpeedT", MassSpeed, Vec),
    MSS_OUTPUT("massSpeedXL", MassSpeed, X, List),
    MSS_TABLE_OUTPUT("massSpeedXT", MassSpeed, X),
    MSS_OUTPUT("massSpeedYL", MassSpeed, Y, List),
    MSS_TABLE_OUTPUT("massSpeedYT", MassSpeed, Y),
    MSS_OUTPUT("massSpeedZL", MassSpeed, Z, List),
    MSS_TABLE_OUTPUT("massSpeedZT", MassSpeed, Z),
    { "testLinkT", Op::TestLinkTable, -1 },
    { "testMassT", Op::TestMassTable, -1 },
    // MSS: the law parameters of mi.lib's laws, by name (LawParam; refused on an xlink
    // whose law does not have it). At the end, so the rows before keep their numbers.
    { "setScale", Op::SetX, int(XField::Scale) },
    { "setKCubic", Op::SetX, int(XField::KCubic) },
    { "setKMax", Op::SetX, int(XField::KMax) },
};

// pmpd's defaults for the interactors' optional parameters (after the mass argument),
// in each kind's argument order (mss_interactors.hpp). Ambient's are per axis (see
// interactorFromArgs).
inline const float* interactorDefaults(InterKind k) {
    static const float circle[kInterParams] = { 0, 0, 0, 0, 0, 0, 0, 0, 1e6f };
    static const float line[kInterParams] = { 0, 0, 0, 0, 0, 1, -1e6f, 1e6f };
    static const float segment[kInterParams] = { 0, 0, 0, 0, 1 };
    static const float sphere[kInterParams] = { 0, 0, 0, 0, 0, 1, 0, 1e6f };
    static const float plane[kInterParams] = { 0, 0, 0, 0, 0, 0, 0, 1, -1e6f, 1e6f };
    static const float cylinder[kInterParams] = { 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 1, -1, 1e6f };
    static const float matrix[kInterParams] = { 0, 0, 1, 0, 1, 2, 2 };
    static const float none[kInterParams] = {};
    switch (k) {
    case InterKind::Circle: return circle;
    case InterKind::Line: return line;
    case InterKind::Segment: return segment;
    case InterKind::Sphere: return sphere;
    case InterKind::Plane: return plane;
    case InterKind::Cylinder: return cylinder;
    case InterKind::Matrix: return matrix;
    default: return none;
    }
}

// An interactor's parameters from command arguments v[0 ..), pmpd's order and defaults.
// Ambient takes F (dim values), Rnd (dim), D, box min (dim), box max (dim).
template <int Dim> Interactor interactorFromArgs(InterKind kind, const float* v, int n) {
    Interactor it {};
    it.kind = int(kind);
    it.tableX = it.tableY = -1;
    it.count = -1;
    auto get = [&](int i, float d) { return i < n ? v[i] : d; };
    if (kind == InterKind::Ambient) {
        for (int k = 0; k < Dim; ++k) {
            it.p[k] = get(k, 0.f);
            it.p[3 + k] = get(Dim + k, 0.f);
            it.p[7 + k] = get(2 * Dim + 1 + k, -1e6f);
            it.p[10 + k] = get(3 * Dim + 1 + k, 1e6f);
        }
        it.p[6] = get(2 * Dim, 0.f);
        for (int k = Dim; k < 3; ++k) {
            it.p[7 + k] = -1e6f;
            it.p[10 + k] = 1e6f;
        }
        return it;
    }
    const float* d = interactorDefaults(kind);
    for (int k = 0; k < kInterParams; ++k)
        it.p[k] = get(k, d[k]);
    return it;
}

#undef MSS_OUTPUT
#undef MSS_TABLE_OUTPUT

inline constexpr int kNumCommands = int(sizeof(kCommands) / sizeof(kCommands[0]));

inline const CommandSpec* findCommand(const char* name) {
    for (const CommandSpec& c : kCommands)
        if (std::strcmp(c.name, name) == 0)
            return &c;
    return nullptr;
}

// Room a network UGen keeps for xlinks and tables that commands create, beyond the
// model's own (MSSController applies the same capacities in a Score).
constexpr int kSpareXLinks = 64;
constexpr int kSpareTables = 64;

// What the host knows that the network does not: its signal inputs and outputs.
struct CommandContext {
    int numInlets;
    int numOutlets;
    Reply* reply = nullptr; // where queries answer (null: queries are refused)
    Changes* changes = nullptr; // where structure commands list what they did (null: nowhere)
    out::TableWrites* tables = nullptr; // where table outputs wait for the step's end (the instance's)
};

namespace detail {

// Reads the command's float arguments with pmpd's defaults for missing ones.
class Args {
public:
    Args(const float* v, int n): mV(v), mN(n) {}
    float get(int i, float dflt = 0.f) const { return i < mN ? mV[i] : dflt; }
    int count() const { return mN; }
    bool allFinite() const { return detail::allFinite(mV, mN); }
    bool index(int i, int limit, int& out) const { return asIndex(get(i, -1.f), limit, out); }

private:
    const float* mV;
    int mN;
};

} // namespace detail

constexpr bool isOutput(Op op) {
    return op == Op::Output || op == Op::OutputTable || op == Op::TestMassTable || op == Op::TestLinkTable;
}

// A test's conditions (code value... , mss::MassTest or LinkTest codes): false, with the
// message, if a code is unknown, names an axis the model lacks or lacks its value(s).
template <int Dim> bool testConditionsValid(bool masses, const float* c, int n, const char* name, Error& err) {
    for (int k = 0; k < n;) {
        int code = -1; // checked as a float first: casting 1e30 to int is undefined (fuzz_commands)
        if (!mss::detail::asIndex(c[k], 1 << 16, code))
            return err.fail("%s: unknown condition code %g", name, double(c[k]));
        const int size = masses ? query::massConditionSize<Dim>(code) : (code >= 0 && code < int(LinkTest::Count) ? 2 : 0);
        if (size == 0 || (masses && !query::massConditionValid<Dim>(code)))
            return err.fail("%s: unknown condition code %g", name, double(c[k]));
        if (k + size > n)
            return err.fail("%s: condition code %d lacks its value(s)", name, code);
        k += size;
    }
    return true;
}

// pmpd's control outputs (mss_outputs.hpp), answered: the lists (chunked replies: first,
// total, values...), the one-element records (index, values...), statistics, counts, and
// massDistance i j -> [i, j, xi - xj.., |xi - xj|] (1D: the difference only). The
// arguments are a selection (out::Selection; massDistance: the two masses).
template <int Dim, typename Real>
bool runOutput(const Network<Dim, Real>& net, const CommandSpec& cmd, const float* argv, int argc, Reply& r, Error& err) {
    using namespace out;
    const char* name = cmd.name;
    const Qty q = qtyOf(cmd.axis);
    const Comp c = compOf(cmd.axis);
    const Form f = formOf(cmd.axis);
    if (!exists<Dim>(q, c))
        return err.refuse(int(Refusal::NotInDimension), "%s: not in a %dD model (pmpd%s has none)", name, Dim,
                          Dim == 1 ? "" : Dim == 2 ? "2d" : "3d");
    const int n = total(net, q);
    const char* kinds = onLinks(q) ? "xlinks" : "masses";
    if (f == Form::Distance) {
        int i = 0, j = 0;
        if (!detail::asIndex(argc > 0 ? argv[0] : -1.f, n, i) || !detail::asIndex(argc > 1 ? argv[1] : -1.f, n, j))
            return err.refuse(int(Refusal::NoElement), "%s: masses %g and %g must be < %d", name,
                              double(argc > 0 ? argv[0] : -1.f), double(argc > 1 ? argv[1] : -1.f), n);
        double d[3];
        r.start(cmd.reply);
        r.add(float(i));
        r.add(float(j));
        for (int k = 0; k < Dim; ++k) {
            d[k] = double(net.position(k, i)) - double(net.position(k, j));
            r.add(float(d[k]));
        }
        if (Dim > 1)
            r.add(float(norm(d, Dim)));
        return true;
    }
    const Selection s { argv, argc };
    float bad = 0.f;
    if (!valid(s, n, bad))
        return err.refuse(int(Refusal::NoElement), "%s: %g is not one of the %d %s (or a range descends)", name,
                          double(bad), n, kinds);
    Status st = Status::Ok;
    switch (f) {
    case Form::List: st = list(net, q, c, s, cmd.reply, r); break;
    case Form::Record: st = records(net, q, c, s, cmd.reply, r); break;
    case Form::Mean:
    case Form::Std: st = statistics(net, q, f == Form::Std, s, cmd.reply, r); break;
    case Form::Number:
        r.start(cmd.reply);
        r.add(float(count(s, n)));
        break;
    default: return err.fail("%s: not an answered output", name);
    }
    // (every element once always fits: answerFloats; only a selection naming elements
    // again and again can ask more)
    if (st == Status::TooLarge)
        return err.refuse(int(Refusal::TooLarge), "%s: the selection names %d %s, more than this UGen's answers hold "
                          "(%d values); name each element once", name, count(s, n), kinds, r.capacity);
    return true;
}

// A table output (xxxT buffer [selection]; testMassT / testLinkT buffer conditions...):
// checked now, queued for the end of the step (CommandContext::tables).
template <int Dim, typename Real>
bool queueTableOutput(const Network<Dim, Real>& net, const CommandSpec& cmd, const detail::Args& a, const float* argv,
                      int argc, const CommandContext& ctx, Error& err) {
    using namespace out;
    const char* name = cmd.name;
    const bool test = cmd.op != Op::OutputTable;
    const int code = test ? out::code(cmd.op == Op::TestMassTable ? Qty::MassPos : Qty::LinkMid, Comp::Vec, Form::TestTable)
                          : cmd.axis;
    if (!test && !exists<Dim>(qtyOf(code), compOf(code)))
        return err.refuse(int(Refusal::NotInDimension), "%s: not in a %dD model", name, Dim);
    if (!detail::isCount(a.get(0, -1.f)))
        return err.fail("%s: the first argument is the table's buffer number, not %g", name, double(a.get(0, -1.f)));
    const float* rest = argv + 1;
    const int nRest = argc > 1 ? argc - 1 : 0;
    if (nRest > TableWrite::kArgs)
        return err.fail("%s: at most %d arguments after the buffer", name, TableWrite::kArgs);
    if (test) {
        if (!testConditionsValid<Dim>(cmd.op == Op::TestMassTable, rest, nRest, name, err))
            return false;
    } else {
        float bad = 0.f;
        const int n = total(net, qtyOf(code));
        if (!valid(Selection { rest, nRest }, n, bad))
            return err.refuse(int(Refusal::NoElement), "%s: %g is not one of the %d %s (or a range descends)", name,
                              double(bad), n, onLinks(qtyOf(code)) ? "xlinks" : "masses");
    }
    if (!ctx.tables)
        return err.fail("%s: a table output needs a host that writes Buffers", name);
    if (ctx.tables->count >= TableWrites::kMax)
        return err.refuse(int(Refusal::Capacity), "%s: more than %d table outputs in one step", name, TableWrites::kMax);
    TableWrite& w = ctx.tables->w[ctx.tables->count++];
    w.name = name;
    w.code = code;
    w.buffer = a.get(0);
    w.argc = nRest;
    for (int k = 0; k < nRest; ++k)
        w.args[k] = rest[k];
    w.data = nullptr;
    w.size = 0;
    w.stride = 1;
    w.live = true;
    return true;
}

// The queries: closestMass x.. -> [index, x..]; grabMass x.. grab -> [index] when it picks
// one (pmpd: later calls with grab = 1 move it to x..; grab = 0 lets go); testMass tag
// (code value)... -> [tag, count, indices...], its L, N and Number forms (TestReport);
// testLink likewise on xlinks; the statistics -> means or standard deviations per axis,
// then of the norm (2D/3D); closestMassN n x.. -> [index, d]... nearest first; massInfo
// [idx] -> one record per mass (query::massInfo), linkInfo likewise per xlink. Answers
// that do not fit the Reply are refused (an error, no reply); within the model's capacity
// every answer fits (answerFloats). The long ones go in several node replies (mss_reply.hpp).
template <int Dim, typename Real>
bool runQuery(Network<Dim, Real>& net, const CommandSpec& cmd, const detail::Args& a, const float* argv, int argc, Reply& r,
              Error& err) {
    const char* name = cmd.name;
    float p[3] = { a.get(0), a.get(1), a.get(2) };
    switch (cmd.op) {
    case Op::ClosestMass: {
        r.start("/mss_closestMass");
        const int m = query::closestMass(net, p);
        if (m < 0)
            return err.fail("closestMass: the model has no masses");
        r.add(float(m));
        for (int k = 0; k < Dim; ++k)
            r.add(net.position(k, m));
        return true;
    }
    case Op::GrabMass: {
        const bool grab = a.get(Dim) > 0.f;
        r.start(nullptr);
        if (!grab) {
            net.setGrabbed(-1);
            return true;
        }
        if (!net.validMass(net.grabbed())) {
            const int m = query::closestMass(net, p);
            if (m < 0)
                return err.fail("grabMass: the model has no masses");
            net.setGrabbed(m);
            r.start("/mss_grabMass");
            r.add(float(m));
            if (Dim > 1)
                return true; // 2D/3D: the picking call does not move it (pmpd)
        }
        for (int k = 0; k < Dim; ++k)
            net.setPosition(k, net.grabbed(), p[k]);
        return true;
    }
    case Op::TestMass:
    case Op::TestLink: {
        const bool masses = cmd.op == Op::TestMass;
        const TestReport form = TestReport(cmd.axis);
        const int first = form == TestReport::One ? 2 : 1; // tag [idx] conditions...
        const float* c = argv + first;
        const int n = argc > first ? argc - first : 0;
        if (!testConditionsValid<Dim>(masses, c, n, name, err))
            return false;
        const int total = masses ? net.numMasses() : net.numXLinks();
        const char* kind = masses ? "mass" : "xlink";
        const char* kinds = masses ? "masses" : "xlinks";
        auto passes = [&](int i) { return masses ? query::massPasses(net, i, c, n) : query::linkPasses(net, i, c, n); };
        int only = -1;
        if (form == TestReport::One && !a.index(1, total, only))
            return err.refuse(int(Refusal::NoElement), "%s: no %s at index %g (the model has %d)", name, kind,
                              double(a.get(1, -1.f)), total);
        static const char* const kNames[2][4] = {
            { "/mss_testMass", "/mss_testMassL", "/mss_testMassN", "/mss_testMassNumber" },
            { "/mss_testLink", "/mss_testLinkL", "/mss_testLinkN", "/mss_testLinkNumber" },
        };
        const char* reply = kNames[masses ? 0 : 1][int(form)];
        // the indices (tag, count, indices...) and the flags (tag, flags...): any length,
        // split into node replies that each start with the tag (and the count)
        if (!r.fits(form == TestReport::Indices || form == TestReport::Flags ? 2 + long(total) : 3))
            return err.refuse(int(Refusal::TooLarge), "%s: %d %s do not fit this UGen's answers (%d values)", name,
                              total, kinds, r.capacity); // (never within the capacity: answerFloats)
        if (form == TestReport::Indices)
            r.startSplit(reply, 2);
        else if (form == TestReport::Flags)
            r.startSplit(reply, 1);
        else
            r.start(reply);
        r.add(a.get(0));
        int count = 0;
        switch (form) {
        case TestReport::Indices:
            r.add(0.f); // the count, filled below
            for (int i = 0; i < total; ++i)
                if (passes(i)) {
                    ++count;
                    r.add(float(i));
                }
            r.values[1] = float(count);
            break;
        case TestReport::Flags:
            for (int i = 0; i < total; ++i)
                r.add(passes(i) ? 1.f : 0.f);
            break;
        case TestReport::One:
            r.add(float(only));
            r.add(passes(only) ? 1.f : 0.f);
            break;
        case TestReport::Number:
            for (int i = 0; i < total; ++i)
                count += passes(i) ? 1 : 0;
            r.add(float(count));
            break;
        }
        return true;
    }
    case Op::ClosestMassN: {
        // closestMassN n x..: the n nearest (fewer if the model has fewer), nearest first
        int count = 0;
        if (!a.index(0, query::kMaxClosest + 1, count) || count < 1)
            return err.fail("%s: n must be 1 to %d, not %g", name, query::kMaxClosest, double(a.get(0)));
        if (net.numMasses() == 0)
            return err.fail("%s: the model has no masses", name);
        const float q[3] = { a.get(1), a.get(2), a.get(3) };
        r.startSplit("/mss_closestMassN", 0); // up to 512 values: split as the long answers
        query::closestMasses(net, q, count, r);
        return true;
    }
    case Op::MassInfo:
    case Op::LinkInfo: {
        // massInfo / linkInfo [idx]: one record per element (every one without an index)
        const bool masses = cmd.op == Op::MassInfo;
        const int total = masses ? net.numMasses() : net.numXLinks();
        const int size = masses ? query::massInfoSize<Dim>() : query::linkInfoSize<Dim>();
        int i = 0;
        if (a.count() > 0 && !a.index(0, total, i))
            return err.refuse(int(Refusal::NoElement), "%s: no %s at index %g (the model has %d)", name,
                              masses ? "mass" : "xlink",
                            double(a.get(0)), total);
        const int last = a.count() > 0 ? i : total - 1;
        if (!r.fits(long(last - i + 1) * size)) // (never within the capacity: answerFloats)
            return err.refuse(int(Refusal::TooLarge), "%s: %d %s do not fit this UGen's answers (at most %d); ask %s idx", name, last - i + 1,
                            masses ? "masses" : "xlinks", r.capacity / size, name);
        r.startRecords(masses ? "/mss_massInfo" : "/mss_linkInfo", size);
        for (; i <= last; ++i)
            masses ? query::massInfo(net, i, r) : query::linkInfo(net, i, r);
        return true;
    }
    case Op::Stat: {
        const QueryStat s = QueryStat(cmd.axis);
        static const char* const kNames[] = { "/mss_massPosMean",   "/mss_massPosStd",     "/mss_massSpeedMean",
                                              "/mss_massSpeedStd",  "/mss_massForceMean",  "/mss_massForceStd",
                                              "/mss_linkLengthMean", "/mss_linkLengthStd" };
        r.start(kNames[int(s)]);
        const bool sd = s == QueryStat::PosStd || s == QueryStat::SpeedStd || s == QueryStat::ForceStd
            || s == QueryStat::LinkLengthStd;
        if (s == QueryStat::LinkLengthMean || s == QueryStat::LinkLengthStd) {
            query::linkLengthStatistics(net, sd, r);
            return true;
        }
        const Quantity q = s <= QueryStat::PosStd ? Quantity::Pos
            : s <= QueryStat::SpeedStd            ? Quantity::Vel
                                                  : Quantity::PendingForce; // pmpd's force: the accumulator
        query::massStatistics(net, q, sd, r);
        return true;
    }
    case Op::Output: return runOutput(net, cmd, argv, argc, r, err);
    default: return err.fail("%s: not a query", name);
    }
}

// The floats of the largest answer a model of capacity `cap` gives when each element is
// named once (every output row of kCommands over all its masses or xlinks: the lists in
// their replies of 256, the records; massInfo and linkInfo of every element; testMass's
// and testLink's indices and flags of every element; closestMassN's pairs and the small
// answers: at least Reply::kMinFloats). The network hosts give their Reply this much, in
// the unit's one block: a model grown by live edits or replaced by one that fits (the
// counts never exceed the capacity) always fits it.
template <int Dim> long answerFloats(const Capacity& cap) {
    using namespace out;
    auto atLeast = [](long& m, long v) { m = v > m ? v : m; };
    long most = Reply::kMinFloats;
    const long masses = cap.masses > 0 ? cap.masses : 0, xlinks = cap.xLinks > 0 ? cap.xLinks : 0;
    for (int k = 0; k < kNumCommands; ++k) {
        const CommandSpec& c = kCommands[k];
        if (c.op != Op::Output || !exists<Dim>(qtyOf(c.axis), compOf(c.axis)))
            continue;
        const long n = onLinks(qtyOf(c.axis)) ? xlinks : masses;
        const int w = width<Dim>(qtyOf(c.axis), compOf(c.axis));
        if (formOf(c.axis) == Form::List)
            atLeast(most, listFloats(n * w));
        else if (formOf(c.axis) == Form::Record)
            atLeast(most, n * (2 + w));
    }
    atLeast(most, masses * query::massInfoSize<Dim>());
    atLeast(most, xlinks * query::linkInfoSize<Dim>());
    atLeast(most, 2 + (masses > xlinks ? masses : xlinks));
    return most;
}


template <int Dim, typename Real>
bool runCommand(Network<Dim, Real>& net, const CommandSpec& cmd, const float* argv, int argc, const CommandContext& ctx,
                Error& err) {
    detail::Args a(argv, argc);
    const char* name = cmd.name;
    if (!a.allFinite())
        return err.fail("%s: arguments must be finite numbers", name);
    if (cmd.op != Op::SetX && cmd.op != Op::Interact && cmd.op != Op::Stat && cmd.op != Op::TestMass
        && cmd.op != Op::TestLink && !isOutput(cmd.op) && cmd.axis >= Dim)
        return err.refuse(int(Refusal::NotInDimension), "%s: a %dD model has no %c axis", name, Dim, "XYZ"[cmd.axis]);

    int i = 0, j = 0;
    auto needMass = [&](int arg) {
        return a.index(arg, net.numMasses(), i) ||
            err.refuse(int(Refusal::NoElement), "%s: no mass at index %g (the model has %d)", name, double(a.get(arg, -1.f)),
                       net.numMasses());
    };
    auto needLink = [&]() {
        return a.index(0, net.numLinks(), i) ||
            err.refuse(int(Refusal::NoElement), "%s: no link at index %g (the model has %d)", name, double(a.get(0, -1.f)),
                       net.numLinks());
    };
    auto needNL = [&]() {
        return a.index(0, net.numNLLinks(), i) ||
            err.refuse(int(Refusal::NoElement), "%s: no NLlink at index %g (the model has %d)", name, double(a.get(0, -1.f)),
                       net.numNLLinks());
    };
    auto needMultiD = [&]() { return Dim > 1 || err.refuse(int(Refusal::NotInDimension), "%s: not available in 1D models (pmpd has none)", name); };
    auto needX = [&]() {
        return a.index(0, net.numXLinks(), i) ||
            err.refuse(int(Refusal::NoElement), "%s: no xlink at index %g (the model has %d)", name, double(a.get(0, -1.f)),
                       net.numXLinks());
    };
    auto needTwoMasses = [&]() {
        if (!a.index(0, net.numMasses(), i) || !a.index(1, net.numMasses(), j) || i == j)
            return err.refuse(int(Refusal::NoElement), "%s: masses %g and %g must be distinct and < %d", name,
                              double(a.get(0, -1.f)),
                            double(a.get(1, -1.f)), net.numMasses());
        if (net.numXLinks() >= net.capacity().xLinks)
            return err.refuse(int(Refusal::Capacity), "%s: too many xlinks (capacity %d)", name, net.capacity().xLinks);
        return true;
    };
    // pmpd's control link defaults; the damper starts from the current length.
    auto newX = [&](LawKind kind) {
        typename Network<Dim, Real>::XLinkType l {};
        l.kind = int(kind);
        l.a = i;
        l.b = j;
        l.c = -1;
        l.pow = 1.f;
        l.lMin = Dim == 1 ? kDefaultMin : 0.f;
        l.lMax = kDefaultMax;
        l.param(LawParam::KL) = l.param(LawParam::DL) = 1.f; // as in a model's xlink (tLink overwrites them)
        l.active = 1;
        return l;
    };

    auto changed = [&](int record, int index) {
        if (ctx.changes)
            ctx.changes->add(record, index);
    };

    switch (cmd.op) {
    case Op::Mass: {
        // 1D: M X;  2D: M X Y DEnv;  3D: M X Y Z DEnv
        float x[3] = { a.get(0 + 1), a.get(2), a.get(3) };
        float dEnv = Dim > 1 ? a.get(1 + Dim) : 0.f;
        const int m = net.addMass(a.get(0), x, dEnv, 0.f);
        if (m < 0)
            return err.refuse(int(Refusal::Capacity), "mass: too many masses (capacity %d)", net.capacity().masses);
        changed(format::RMass, m);
        return true;
    }
    case Op::Link: {
        // 1D: m1 m2 K D, as pmpd~ (a 5th argument is ignored; setL sets a signed rest length).
        // 2D/3D: m1 m2 K D L0.
        if (!a.index(0, net.numMasses(), i) || !a.index(1, net.numMasses(), j))
            return err.refuse(int(Refusal::NoElement), "link: masses %g and %g must be < %d", double(a.get(0, -1.f)),
                              double(a.get(1, -1.f)),
                            net.numMasses());
        if (net.numLinks() >= net.capacity().links)
            return err.refuse(int(Refusal::Capacity), "link: too many links (capacity %d)", net.capacity().links);
        net.addLink(i, j, a.get(2), a.get(3), Dim == 1 ? 0.f : a.get(4), net.currentLength(i, j));
        changed(format::RLink, net.numLinks() - 1);
        return true;
    }
    case Op::NLLink: {
        if (a.count() < 2)
            return err.fail("NLlink: needs at least 2 arguments (m1 m2 [K D Pow L0 Lmin Lmax])");
        if (!a.index(0, net.numMasses(), i) || !a.index(1, net.numMasses(), j))
            return err.refuse(int(Refusal::NoElement), "NLlink: masses %g and %g must be < %d", double(a.get(0, -1.f)),
                            double(a.get(1, -1.f)), net.numMasses());
        if (net.numNLLinks() >= net.capacity().nlLinks)
            return err.refuse(int(Refusal::Capacity), "NLlink: too many NLlinks (capacity %d)", net.capacity().nlLinks);
        float L0 = a.get(5);
        float L = net.currentLength(i, j);
        net.addNLLink(i, j, a.get(2), a.get(3), a.get(4, 1.f), L0, a.get(6, kDefaultMin), a.get(7, kDefaultMax),
                      Dim == 1 ? L - L0 : L);
        changed(format::RNLLink, net.numNLLinks() - 1);
        return true;
    }
    case Op::InPos:
    case Op::InForce: {
        int inlet;
        if (!a.index(0, ctx.numInlets, inlet))
            return err.fail("%s: no inlet %g (the UGen has %d inputs)", name, double(a.get(0, -1.f)), ctx.numInlets);
        if (!needMass(1))
            return false;
        InKind kind = cmd.op == Op::InPos ? InKind::Pos : InKind::Force;
        if (!net.addInBinding({ kind, cmd.axis, inlet, i, a.get(2) }))
            return err.refuse(int(Refusal::Capacity), "%s: too many input bindings (capacity %d)", name,
                              net.capacity().inBindings);
        if (ctx.changes) {
            namespace f = format::rec::inBinding;
            float* r = ctx.changes->binding;
            r[f::kind] = float(int(kind));
            r[f::axis] = float(cmd.axis);
            r[f::inlet] = float(inlet);
            r[f::mass] = float(i);
            r[f::gain] = a.get(2);
        }
        changed(format::RInBinding, net.numInBindings() - 1);
        return true;
    }
    case Op::OutPos:
    case Op::OutSpeed:
    case Op::OutSpeedNorm: {
        int outlet;
        if (!a.index(0, ctx.numOutlets, outlet))
            return err.fail("%s: no outlet %g (the UGen has %d outputs)", name, double(a.get(0, -1.f)),
                            ctx.numOutlets);
        if (!needMass(1))
            return false;
        OutKind kind = cmd.op == Op::OutPos ? OutKind::Pos : OutKind::Speed;
        int axis = cmd.axis < 0 ? 0 : cmd.axis;
        if (cmd.op == Op::OutSpeedNorm && Dim > 1)
            kind = OutKind::SpeedNorm;
        if (!net.addOutBinding({ kind, axis, outlet, i, a.get(2) }))
            return err.refuse(int(Refusal::Capacity), "%s: too many output bindings (capacity %d)", name,
                              net.capacity().outBindings);
        if (ctx.changes) {
            namespace f = format::rec::outBinding;
            float* r = ctx.changes->binding;
            r[f::kind] = float(int(kind));
            r[f::axis] = float(kind == OutKind::SpeedNorm ? 0 : axis);
            r[f::outlet] = float(outlet);
            r[f::mass] = float(i);
            r[f::gain] = a.get(2);
        }
        changed(format::ROutBinding, net.numOutBindings() - 1);
        return true;
    }
    case Op::Pos:
        if (!needMass(0))
            return false;
        net.setPosition(cmd.axis, i, a.get(1));
        return true;
    case Op::Force:
        if (!needMass(0))
            return false;
        net.addForce(cmd.axis, i, a.get(1));
        return true;
    case Op::ForceAll:
        if (Dim > 1)
            return err.refuse(int(Refusal::NotInDimension), "float: only pmpd~ (1D) adds a float to every mass's force; use forceX in %dD", Dim);
        net.addForceAll(a.get(0));
        return true;
    case Op::SetK:
        if (!needLink())
            return false;
        net.setLinkK(i, a.get(1));
        return true;
    case Op::SetD:
        if (!needLink())
            return false;
        net.setLinkD(i, a.get(1));
        return true;
    case Op::SetL:
        if (!needLink())
            return false;
        net.setLinkL(i, a.get(1));
        return true;
    case Op::SetLCurrent:
        if (!needLink())
            return false;
        net.setLinkLCurrent(i, a.get(1, 1.f));
        changed(format::RLink, i);
        return true;
    case Op::SetM:
        if (!needMass(0))
            return false;
        net.setMass(i, a.get(1));
        return true;
    case Op::SetDEnv: // 1D too: an MSS extension (pmpd~ has none; pmpd's setDEnv has)
        if (!needMass(0))
            return false;
        net.setDEnv(i, a.get(1));
        return true;
    case Op::SetDEnvOffset:
        if (!needMass(0))
            return false;
        net.setDEnvOffset(i, a.get(1));
        return true;
    case Op::SetNLK:
        if (!needNL())
            return false;
        net.setNLK(i, a.get(1));
        if (a.count() > 2)
            net.setNLPow(i, a.get(2));
        return true;
    case Op::SetNLKPow:
        if (!needNL())
            return false;
        net.setNLPow(i, a.get(1));
        return true;
    case Op::SetNLD:
        if (!needNL())
            return false;
        net.setNLD(i, a.get(1));
        return true;
    case Op::SetNLL:
        if (!needNL())
            return false;
        net.setNLL(i, a.get(1));
        return true;
    case Op::SetNLLMin:
        if (!needNL())
            return false;
        net.setNLLMin(i, a.get(1));
        return true;
    case Op::SetNLLMax:
        if (!needNL())
            return false;
        net.setNLLMax(i, a.get(1));
        return true;
    case Op::SetNLLCurrent:
        if (!needNL())
            return false;
        net.setNLLCurrent(i, a.get(1, 1.f));
        changed(format::RNLLink, i);
        return true;
    case Op::Min:
        net.setMin(cmd.axis, a.get(0));
        return true;
    case Op::Max:
        net.setMax(cmd.axis, a.get(0));
        return true;
    case Op::MinAll:
    case Op::MaxAll:
        if (a.count() < Dim)
            return err.fail("%s: needs %d value(s), one per axis", name, Dim);
        for (int k = 0; k < Dim; ++k)
            (cmd.op == Op::MinAll) ? net.setMin(k, a.get(k)) : net.setMax(k, a.get(k));
        return true;
    case Op::Reset:
        net.clear();
        changed(kRecordAll, -1);
        return true;
    case Op::TabLink: {
        // pmpd: tabLink m1 m2 arrayK K_L arrayD D_L, arrays as buffer numbers (-1: none, the
        // identity). K = D = 1; K_L, D_L <= 0 -> 1; the K table is indexed by the length.
        if (!needTwoMasses())
            return false;
        auto l = newX(LawKind::Table);
        l.K = l.D = 1.f;
        l.param(LawParam::KL) = a.get(3) > 0.f ? a.get(3) : 1.f;
        l.param(LawParam::DL) = a.get(5) > 0.f ? a.get(5) : 1.f;
        // MSS extension: a 7th argument n morphs between the K tables in buffers
        // arrayK .. arrayK + n - 1 (setMorph chooses the position).
        const float nK = a.get(6, 1.f);
        if (!(nK >= 1.f && nK <= 64.f && nK == std::floor(nK)))
            return err.fail("tabLink: the number of K tables must be 1 to 64, not %g", double(nK));
        // both sides checked before either adds a table: a refused command changes nothing
        int needed = 0;
        for (int side = 0; side < 2; ++side) {
            const float buf = a.get(2 + 2 * side, -1.f);
            const int count = side == 0 ? int(nK) : 1;
            if (buf < 0.f)
                continue;
            if (!detail::isCount(buf) || !detail::isCount(buf + float(count - 1)))
                return err.fail("tabLink: %g is not a buffer number", double(buf));
            needed += count;
        }
        if (net.numTables() + needed > net.capacity().tables)
            return err.refuse(int(Refusal::Capacity), "tabLink: too many tables (capacity %d)", net.capacity().tables);
        for (int side = 0; side < 2; ++side) {
            float buf = a.get(2 + 2 * side, -1.f);
            if (buf < 0.f)
                continue;
            const int count = side == 0 ? int(nK) : 1;
            const int before = net.numTables();
            int first = count == 1 ? net.findOrAddTable(buf) : net.addTable(buf);
            for (int k = 1; k < count; ++k)
                net.addTable(buf + float(k));
            for (int t = before; t < net.numTables(); ++t)
                changed(format::RTable, t);
            (side == 0 ? l.kTable : l.dTable) = first;
            (side == 0 ? l.kCount : l.dCount) = count;
        }
        l.lPrev = net.xLength(l);
        changed(format::RXLink, net.addXLink(l));
        return true;
    }
    case Op::PmpdLink: {
        // pmpd/pmpd2d/pmpd3d `link`: m1 m2 [K D Pow Lmin Lmax]; L0 = the current length
        if (!needTwoMasses())
            return false;
        auto l = newX(LawKind::Power);
        l.K = a.get(2);
        l.D = a.get(3);
        l.pow = a.get(4, 1.f);
        l.lMin = a.get(5, kDefaultMin);
        l.lMax = a.get(6, kDefaultMax);
        l.lPrev = l.L0 = net.xLength(l);
        changed(format::RXLink, net.addXLink(l));
        return true;
    }
    case Op::TLink: {
        // tLink m1 m2 K D Vx Vy [Vz] [Pow Lmin=0 Lmax]; V normalised
        if (!needMultiD() || !needTwoMasses())
            return false;
        auto l = newX(LawKind::TLink);
        l.K = a.get(2);
        l.D = a.get(3);
        float q = 0.f;
        for (int k = 0; k < Dim; ++k)
            q += a.get(4 + k) * a.get(4 + k);
        if (!(q > 0.f))
            return err.fail("tLink: the direction vector must not be zero");
        for (int k = 0; k < Dim; ++k)
            l.param(tLinkDir(k)) = a.get(4 + k) / std::sqrt(q);
        l.pow = a.get(4 + Dim, 1.f);
        l.lMin = a.get(5 + Dim, 0.f);
        l.lMax = a.get(6 + Dim, kDefaultMax);
        l.lPrev = l.L0 = net.xLength(l);
        changed(format::RXLink, net.addXLink(l));
        return true;
    }
    case Op::Hinge: {
        // pmpd2d: hinge m1 m2 m3 [K D]: angular spring at m2; rest angle = the current one
        if (Dim != 2)
            return err.refuse(int(Refusal::NotInDimension), "hinge: only 2D models have hinges (as pmpd2d)");
        int c;
        if (!needTwoMasses())
            return false;
        if (!a.index(2, net.numMasses(), c) || c == j)
            return err.refuse(int(Refusal::NoElement), "hinge: masses %g %g %g must exist (m2 distinct from the others)",
                              double(a.get(0, -1.f)), double(a.get(1, -1.f)), double(a.get(2, -1.f)));
        auto l = newX(LawKind::Hinge);
        l.c = c;
        l.K = a.get(3);
        l.D = a.get(4);
        l.lMin = -4.f;
        l.lMax = 4.f;
        l.lPrev = l.L0 = net.xLength(l);
        changed(format::RXLink, net.addXLink(l));
        return true;
    }
    case Op::SetX: {
        if (!needX())
            return false;
        auto& l = net.xlink(i);
        const float v = a.get(1);
        const XField field = XField(cmd.axis);
        const LawKind law = LawKind(l.kind);
        if (field == XField::Scale || field == XField::KCubic || field == XField::KMax) {
            const LawParam q = field == XField::Scale ? LawParam::Scale : field == XField::KCubic ? LawParam::KCubic : LawParam::KMax;
            if (!lawHasParam(law, q))
                return err.refuse(int(Refusal::BadArgument), "%s: xlink %d is a %s link, which has no %s", name, i,
                                  format::kLawNames[l.kind], kLawParamNames[int(q)]);
            l.param(q) = v;
            return true;
        }
        switch (field) {
        case XField::K: l.K = v; break;
        case XField::D: l.D = v; break;
        case XField::Pow: l.pow = v; break;
        case XField::L: l.L0 = v; break;
        case XField::LMin: l.lMin = v; break;
        case XField::LMax: l.lMax = v; break;
        case XField::Morph: l.morph = v; break;
        // pmpd keeps K_L and D_L in every link and only tabLinks read them: elsewhere they
        // change nothing (here the slots are other laws' parameters, a tLink's direction)
        case XField::KTab:
            if (law == LawKind::Table)
                l.param(LawParam::KL) = v > 0.f ? v : 1.f;
            break;
        case XField::DTab:
            if (law == LawKind::Table)
                l.param(LawParam::DL) = v > 0.f ? v : 1.f;
            break;
        case XField::DOffset: l.dOffset = v; break;
        case XField::FMax: l.fMax = v; break;
        case XField::Creep: l.creep = v; break;
        case XField::Plastic: l.plastic = v; break;
        default: break; // the law parameters, above
        }
        return true;
    }
    case Op::SetXLCurrent:
        if (!needX())
            return false;
        net.setXLCurrent(i, a.get(1, 1.f));
        changed(format::RXLink, i);
        return true;
    case Op::SetActive:
    case Op::SetInactive:
        if (!needX())
            return false;
        net.setXActive(i, cmd.op == Op::SetActive);
        return true;
    case Op::SetEnd1:
    case Op::SetEnd2:
    case Op::SetEnd: {
        if (!needX())
            return false;
        const auto& l = net.xlink(i);
        if (l.kind == int(LawKind::Hinge))
            return err.fail("%s: hinges cannot be reconnected", name);
        auto massArg = [&](int arg, int& m) {
            if (!a.index(arg, net.numMasses(), m))
                m = -1;
        };
        int m1 = l.a, m2 = l.b;
        if (cmd.op == Op::SetEnd1 || cmd.op == Op::SetEnd)
            massArg(1, m1);
        if (cmd.op == Op::SetEnd2)
            massArg(1, m2);
        if (cmd.op == Op::SetEnd)
            massArg(2, m2);
        if (!net.setXEnds(i, m1, m2))
            return err.refuse(int(Refusal::NoElement), "%s: masses must exist and differ", name);
        changed(format::RXLink, i);
        return true;
    }
    case Op::SetBreak: {
        // setBreak link length [force]: breaks beyond either (0: never)
        if (!needX())
            return false;
        auto& l = net.xlink(i);
        l.breakLength = a.get(1);
        l.breakForce = a.get(2);
        return true;
    }
    case Op::SetSpeedLimit:
        if (!needMass(0))
            return false;
        net.setSpeedLimit(i, a.get(1));
        return true;
    case Op::SetOverdamp:
        if (!needMass(0))
            return false;
        net.setOverdamp(i, a.get(1));
        return true;
    case Op::Gravity:
        for (int k = 0; k < Dim; ++k)
            net.setGravity(k, a.get(k));
        return true;
    case Op::MassMin:
    case Op::MassMax:
        if (!needMass(0))
            return false;
        if (a.count() < 2)
            return err.fail("%s: give the mass and at least one bound", name);
        for (int k = 0; k < Dim && k + 1 < a.count(); ++k) {
            if (cmd.op == Op::MassMin)
                net.setMassMin(k, i, a.get(k + 1));
            else
                net.setMassMax(k, i, a.get(k + 1));
        }
        return true;
    case Op::Interact: {
        // iXxx mass|-1 params...: once, on one mass or every mass (pmpd's first argument)
        const InterKind kind = InterKind(cmd.axis);
        if (!inter::existsIn(kind, Dim))
            return err.refuse(int(Refusal::NotInDimension), "%s: not available in %dD models", name, Dim);
        const float target = a.get(0, -2.f);
        if (target != -1.f && !needMass(0))
            return false;
        Interactor it = interactorFromArgs<Dim>(kind, argc > 1 ? argv + 1 : argv, argc > 1 ? argc - 1 : 0);
        if (kind == InterKind::Matrix) {
            // K Xmin Xmax Ymin Ymax nx ny bufX [bufY]: tables by buffer number
            const float bx = a.get(8, -1.f), by = a.get(9, -1.f);
            if (!detail::isCount(bx) || !(by == -1.f || detail::isCount(by)))
                return err.fail("iMatrix: table buffers %g, %g are not buffer numbers", double(bx), double(by));
            if (net.numTables() + 2 > net.capacity().tables)
                return err.refuse(int(Refusal::Capacity), "iMatrix: too many tables (capacity %d)", net.capacity().tables);
            const int before = net.numTables();
            it.tableX = net.findOrAddTable(bx);
            it.tableY = by >= 0.f ? net.findOrAddTable(by) : -1;
            for (int t = before; t < net.numTables(); ++t)
                changed(format::RTable, t);
            it.p[7] = it.p[8] = 0.f;
        }
        net.applyInteractorOnce(it, target == -1.f ? -1 : i);
        return true;
    }
    case Op::SetPosState:
    case Op::AddPos:
    case Op::SetSpeed:
    case Op::SetForce: {
        // mass v (one axis) or mass v.. (one per axis)
        if (!needMass(0))
            return false;
        const int first = cmd.axis < 0 ? 0 : cmd.axis, last = cmd.axis < 0 ? Dim - 1 : cmd.axis;
        if (a.count() < 2 + last - first)
            return err.fail("%s: needs the mass and %d value(s)", name, last - first + 1);
        for (int k = first; k <= last; ++k) {
            const float v = a.get(1 + k - first);
            switch (cmd.op) {
            case Op::SetPosState:
                net.setPosition(k, i, v);
                net.setVelocity(k, i, 0.f);
                net.setForce(k, i, 0.f);
                break;
            case Op::AddPos: net.addPosition(k, i, v); break;
            case Op::SetSpeed: net.setVelocity(k, i, v); break;
            default: net.setForce(k, i, v); break;
            }
        }
        return true;
    }
    case Op::SetFixed:
    case Op::SetMobile: {
        if (!needMass(0))
            return false;
        const float M = net.massM(i);
        if (cmd.op == Op::SetFixed)
            net.setMass(i, M > 0.f ? -M : M);
        else
            net.setMass(i, M < 0.f ? -M : (M > 0.f ? M : 1.f));
        return true;
    }
    case Op::DelMass:
    case Op::DelLink: {
        // pmpd's delMass / delLink: the elements after it move down, nothing is re-sorted
        const bool mass = cmd.op == Op::DelMass;
        if (mass ? !needMass(0) : !needX())
            return false;
        if (const char* why = net.deletionBlocker(mass ? 0 : 1, i))
            return err.refuse(int(Refusal::BadArgument), "%s: %s %d is in use: %s (nothing deleted)", name,
                              mass ? "mass" : "xlink", i, why);
        if (mass)
            net.removeMass(i);
        else
            net.removeXLink(i);
        changed(kRecordRemoved, i);
        return true;
    }
    case Op::AddL: {
        // addL xlink v: L0 += v; addL xlink: L0 += the current length (2D/3D: the length the
        // last step measured, pmpd's `distance`; 1D: x2 - x1 now, pmpd's sign, quirk Q-C2)
        if (!needX())
            return false;
        auto& l = net.xlink(i);
        if (l.kind == int(LawKind::Hinge))
            return err.fail("addL: hinges have a rest angle, not a length");
        float add = a.get(1);
        if (a.count() < 2)
            add = Dim == 1 ? float(net.position(0, l.b) - net.position(0, l.a)) : float(l.lPrev);
        l.L0 = l.L0 + add;
        changed(format::RXLink, i);
        return true;
    }
    case Op::SetPosSpherical: {
        // setPosSpherical mass r theta phi: x = r cos(theta), y = r sin(theta) cos(phi),
        // z = r sin(theta) sin(phi), computed in double and rounded (pmpd3d_set.c); velocity
        // and force become 0, as setPos
        if (Dim != 3)
            return err.refuse(int(Refusal::NotInDimension), "setPosSpherical: only 3D models (pmpd3d) have it");
        if (!needMass(0))
            return false;
        if (a.count() < 4)
            return err.fail("setPosSpherical: needs the mass, r, theta and phi");
        const double r = a.get(1), th = a.get(2), ph = a.get(3);
        const float x[3] = { float(r * std::cos(th)), float(r * std::sin(th) * std::cos(ph)),
                             float(r * std::sin(th) * std::sin(ph)) };
        for (int k = 0; k < Dim; ++k) {
            net.setPosition(k, i, x[k]);
            net.setVelocity(k, i, 0.f);
            net.setForce(k, i, 0.f);
        }
        return true;
    }
    case Op::ClosestMass:
    case Op::GrabMass:
    case Op::TestMass:
    case Op::TestLink:
    case Op::Stat:
    case Op::ClosestMassN:
    case Op::MassInfo:
    case Op::LinkInfo:
    case Op::Output:
        if (!ctx.reply)
            return err.fail("%s: a query needs a host that replies", name);
        return runQuery(net, cmd, a, argv, argc, *ctx.reply, err);
    case Op::OutputTable:
    case Op::TestMassTable:
    case Op::TestLinkTable:
        return queueTableOutput(net, cmd, a, argv, argc, ctx, err);
    case Op::SetInter: {
        // setInter interactor param value: a persistent interactor's parameter, live
        int p;
        if (!a.index(0, net.numInteractors(), i))
            return err.refuse(int(Refusal::NoElement), "setInter: no interactor %g (the model has %d)", double(a.get(0, -1.f)), net.numInteractors());
        if (!a.index(1, kInterParams, p))
            return err.fail("setInter: parameter %g out of range (0..%d)", double(a.get(1, -1.f)), kInterParams - 1);
        net.interactor(i).p[p] = a.get(2);
        return true;
    }
    }
    return err.fail("%s: unknown command", name);
}

} // namespace mss
