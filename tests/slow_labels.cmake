# CTest include file (read when ctest runs, after the discovered GoogleTest tests): labels the
# tests that take over about 5 s in a Release build "slow", so that the sanitized run
# (scripts/test --sanitize, ctest -LE slow) stays short. Long-horizon physics (600 s seas, the
# 3 h phasor check), memory and campaign-engine tests; each also runs, unsanitized, in the
# normal suite.
set(ahc_slow_tests
  Controller.JonswapOverRangeRidesTheBoundsWhereBacksteppingHitsTheStops
  Controller.NominalMismatchOfTwentyPercent
  Controller.HeavySeaHs2
  Controller.HeavySeaHs4
  Controller.HeavySeaHs8
  Controller.FiveTonnePayloadWithOnlyItsMassSet
  Controller.ShaperDoesNotRingTheRopesAxialMode
  Mru.JonswapInRangeWithPrediction
  Mru.OverRangeWithDelayStillHoldsTheBounds
  Mru.OverRangeBimodalSeaReachesSixTenthsOfTheIdeal
  Mru.OverRangeJonswapReachesSixTenthsOfTheIdeal
  Mru.DropoutIsRiddenThroughSpikeRejectedAndThePredictorRecovers
  Runner.MemoryIsConstantInTheRunsDuration
  Campaign.RayEngineMatchesTheLocalOne
  Campaign.ResumesAfterAKillByteIdentically
  Rope.CompensatesAtDepth
  Rope.LoweringStudyWritesItsTable
  Hydro.RopeInACurrentMatchesTheCableEquations
  SeaState.HeavePhasorsStayWithinANanometreOverThreeHours
  Cli.BenchJsonHasEveryKey
  Fault.HardwareFaultsAreDetectedAndEndInTheSafeState
  Fault.MruFaultsStopHoldAndRecover
  Startup.ResetThenRerunIsBitIdenticalThroughTheMruAndSmopa
  # (value-parameterized tests carry their parameter in the name)
  "Shipped/EveryScenario.HoldsTheBoundsFromTimeZero/jonswap  # GetParam() = \"jonswap\""
  "Shipped/EveryScenario.HoldsTheBoundsFromTimeZero/jonswap_overrange  # GetParam() = \"jonswap_overrange\""
  Cli.VideoHasEveryFrameAndAFailingEncoderLosesNoFrame
  "Shipped/EveryScenario.HoldsTheBoundsFromTimeZero/fullscale  # GetParam() = \"fullscale\""
  FullScale.InRangeThroughTheMruReducesTheHeaveByNinetyPercent
  FullScale.OverRangeHoldsTheBoundsAsTheRigDoes
  SixDof.RemoteHeaveFromAnMruTwentyMetresAway
  VesselMotion.StepperFollowsTheDirectSumAndRepeatsOnAJump
  VesselMotion.CraneTipHeaveSpectrumIsTheRaoTransferOfTheWaveSpectrum
  Validity.PayloadSwaysAsThePendulumDrivenAtItsSuspension
  Validity.DeepSceneInABeamSeaIsPhysicalAtTwoDepths
)
# (The Python tests, defined after this file runs, are labelled in tests/CMakeLists.txt.)
foreach(t IN LISTS ahc_slow_tests)
  set_tests_properties("${t}" PROPERTIES LABELS slow)
endforeach()
