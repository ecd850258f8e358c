~VERSION INFORMATION
 VERS.                  1.20:   CWLS LOG ASCII STANDARD -VERSION 1.20
 WRAP.                  YES :   Multiple lines per depth step
~WELL INFORMATION BLOCK
#MNEM.UNIT       DATA TYPE    INFORMATION
 STRT.M        100.0000:
 STOP.M        100.5000:
 STEP.M          0.2500:
 NULL.        -999.2500:
 COMP.             COMPANY:   ANY OIL COMPANY LTD.
 WELL.                WELL:   ANY ET AL 12-34-12-34
~CURVE INFORMATION
 DEPT.M                     :  1  DEPTH
 ACCX.M/S2                  :  2  accelerometer x
 ACCY.M/S2                  :  3  accelerometer y
 ACCZ.G                     :  4  accelerometer z
 MAGX.NT                    :  5  magnetometer x
 MAGY.UT                    :  6  magnetometer y
 MAGZ.GAMMA                 :  7  magnetometer z
~PARAMETER INFORMATION
 BHT .DEGC   35.5000:   BOTTOM HOLE TEMPERATURE
~Other
 a note
~A  DEPTH     ACCX      ACCY
 100.0000
   0.0120  -0.0230   0.9999
   20000.0  1.5  45000.0
 100.2500
   0.0130  -999.2500   1.0001
   20001.0  1.4  44999.0
 100.5000
   0.0140  -0.0210   1.0000
   19999.0  1.6  45001.0
