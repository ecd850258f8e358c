~Version information
VERS.   2.0 : CWLS LOG ASCII STANDARD - VERSION 2.0
WRAP.   NO  : ONE LINE PER DEPTH STEP
~Well information
STRT .m 0 : START INDEX
STOP .m 1.5 : STOP INDEX
STEP .m 0.5 : STEP
NULL.        -999.25 : NULL VALUE
COMP .  : 
WELL .  : 
FLD  .  : 
LOC  .  : 
PROV .  : 
SRVC .  : 
DATE .  : 
UWI  .  : 
~Curve information
DEPT    .m        : measured depth (CSV column 'md')
t       .         : CSV column 't'
gx      .         : CSV column 'gx'
gy      .         : CSV column 'gy'
gz      .         : CSV column 'gz'
bx      .         : CSV column 'bx'
by      .         : CSV column 'by'
bz      .         : CSV column 'bz'
set_inc .         : CSV column 'set_inc'
set_tf  .         : CSV column 'set_tf'
set_azi .         : CSV column 'set_azi'
INC     .deg      : inclination (eq. 2)
TF      .deg      : toolface, uncorrected (eq. 1)
AZI     .deg      : azimuth from the uncorrected toolface (eq. 3)
GTOT    .         : |G|, total gravity
BTOT    .         : |B|, total magnetic field
DIP     .deg      : magnetic dip
TF_C    .deg      : toolface corrected by the calibration table
AZI_C   .deg      : azimuth from the corrected toolface (eq. 3)
FLAG    .         : bits: 1 corrected, 2 extrapolated, 4 passed_through, 8 dead_zone, 16 below_min, 32 vertical, 64 no_magnetic, 128 null_input
~Other information
Written by plumb from the CSV file sv.csv.
plumb simulate survey --seed 1
sensor: plumb-default (paper's noise, residual calibration errors per docs/simulator.md)
site: gravity 9.81 m/s^2, field 50000 nT, dip 70 deg; sample period 0.016 s
units: gx,gy,gz m/s^2; bx,by,bz nT; t s; angles deg
plan: md 0 m + 1.5 m step 0.5 m; 100 samples per frame; inc 0.1 -> 8 deg (wobble 0.05 deg, period 37 m); azi 60 -> 120 deg; tf from 0 deg, 1 turns per 100 m
FLAG: the sum of these bits (the words of the CSV output's flags column):
  1 corrected: inside the table, the toolface correction interpolated and applied
  2 extrapolated: below the table's lowest row, the correction extrapolated and applied
  4 passed_through: above the reference row (or --max-inc), the toolface unchanged
  8 dead_zone: below theta_lim (eq. 7), values present but not trustworthy
  16 below_min: below theta_min (eq. 9), the correction is below the noise
  32 vertical: no toolface at all (x = y = 0)
  64 no_magnetic: no magnetometer reading, no azimuth
  128 null_input: a triad value of the row is NULL: what it needs is NULL too
plumb correct: table t3.min.json (sensor 'tool "7"', source sha256 540ca1dfcd87f0eec56dc50085ba37de0db15b43c2315a687860244ce541bae9), method linear, below the lowest row inverse_sine
dead zone below 0.1643 deg (eq. 7); correction meaningful from - (P_max never reaches 4 sigma_tf between 0.01 and 16 deg: the table's errors are below the noise, the correction is not meaningful anywhere) (eq. 9)
~A
0 0.792 0.0034893288599261783 0.012817551862601835 9.812593748685464 -14809.829254939377 -8463.747246931554 47000.45896662704 0.1 0 60 0.077565 15.228624 44.872852 9.81260274 50000.092 69.997911 0.691200 59.377145 10
0.5 2.392 0.014485834689629426 0.35294188721534814 9.804858306200718 -16867.91484364357 -737.5491183659533 47070.76860760483 2.0786722042493606 1.8 80 2.063299 2.350278 79.485512 9.8112193 50007.2773 69.991106 1.970165 79.858638 1
1 3.992 0.0684503803017708 1.0248922630067099 9.755678334447891 -16315.536985372748 8932.745234117492 46416.96691983555 6.032317950182956 3.6 100 6.010528 3.820989 99.824709 9.80960495 50005.2547 69.972079 3.639551 100.014132 1
1.5 5.592 0.13200424217900886 1.3553378129706886 9.716480681094103 -13328.911792933186 16340.210980528851 45338.32450529106 8 5.4 120 7.977960 5.562824 119.884035 9.81144039 50002.2605 69.968690 5.434032 120.036076 1
