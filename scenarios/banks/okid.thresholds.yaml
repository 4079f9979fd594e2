format_version: 1
structure: dedicated
detector: {type: threshold, persistence: 1, cusum_drift: 0.5, glr_window: 50}
false_alarms_per_hour: 1
margin: 1.2
min_tail_events: 5
hours: 1.105611111111111
runs: 20
channels:
  - {channel: "gyro_x", threshold: 34.61833818208469, level: 28.848615151737242, method: tail, mean: 1.0820842416072824, stddev: 1.5462872022747167, max_statistic: 41.03069401087608, crossings_at_threshold: 1, expected_per_hour: 0.15904543806555407}
  - {channel: "gyro_y", threshold: 72.7691322909445, level: 60.640943575787084, method: tail, mean: 1.0288795435981404, stddev: 1.540617187915511, max_statistic: 73.11291348406407, crossings_at_threshold: 1, expected_per_hour: 0.1864360130744793}
  - {channel: "gyro_z", threshold: 58.93203423798183, level: 49.11002853165153, method: tail, mean: 1.0044153409705339, stddev: 1.4621106838775604, max_statistic: 62.249292409460374, crossings_at_threshold: 1, expected_per_hour: 0.06259415609128977}
  - {channel: "acc_x", threshold: 26.368569128590828, level: 21.973807607159024, method: tail, mean: 0.9983502476943792, stddev: 1.4154893379796782, max_statistic: 21.64881725507447, crossings_at_threshold: 0, expected_per_hour: 0.11079899997220344}
  - {channel: "acc_y", threshold: 34.73410613626481, level: 28.945088446887343, method: tail, mean: 1.0036288925431607, stddev: 1.4506287596059089, max_statistic: 31.598377848318766, crossings_at_threshold: 0, expected_per_hour: 0.1789026384426343}
  - {channel: "acc_z", threshold: 41.886046566835454, level: 34.905038805696215, method: tail, mean: 0.9672842316974076, stddev: 1.534382216619331, max_statistic: 44.33673511762659, crossings_at_threshold: 1, expected_per_hour: 0.1547781060702244}
  - {channel: "mag_x", threshold: 26.251914625251647, level: 21.87659552104304, method: tail, mean: 0.9917997403710093, stddev: 1.4200847291628853, max_statistic: 22.693857040979584, crossings_at_threshold: 0, expected_per_hour: 0.1274492446926148}
  - {channel: "mag_y", threshold: 32.91449713169674, level: 27.428747609747287, method: tail, mean: 1.0067956947869796, stddev: 1.4732852054032206, max_statistic: 31.51241987763718, crossings_at_threshold: 0, expected_per_hour: 0.1431059845227643}
  - {channel: "mag_z", threshold: 25.079791775416446, level: 20.899826479513706, method: tail, mean: 0.9960866693803888, stddev: 1.4180127129812814, max_statistic: 22.0513143490458, crossings_at_threshold: 0, expected_per_hour: 0.12329652126509619}
  - {channel: "gps_x", threshold: 112.18522213953602, level: 93.48768511628002, method: tail, mean: 0.9761280487231521, stddev: 2.684976595801887, max_statistic: 101.90964287635464, crossings_at_threshold: 0, expected_per_hour: 0.21590561469741093}
  - {channel: "gps_y", threshold: 34.07873986673128, level: 28.398949888942735, method: tail, mean: 0.9730593459724926, stddev: 1.519058262757024, max_statistic: 28.50962576098037, crossings_at_threshold: 0, expected_per_hour: 0.13630010055244116}
  - {channel: "gps_z", threshold: 69.28515209483467, level: 57.737626745695565, method: tail, mean: 1.0147515387988477, stddev: 2.085396188739998, max_statistic: 57.0545915124197, crossings_at_threshold: 0, expected_per_hour: 0.2775198035449214}
  - {channel: "gyro_x.flat", threshold: 3.8223504373956385, level: 3.185292031163032, method: tail, mean: 1.312764271919282, stddev: 0.2621381872195018, max_statistic: 3.2419918011925457, crossings_at_threshold: 0, expected_per_hour: 0.017390867075209406, collapse_of: increment}
  - {channel: "gyro_y.flat", threshold: 4.199875653111982, level: 3.499896377593318, method: tail, mean: 1.407147703706663, stddev: 0.2868535524714698, max_statistic: 3.354784872022925, crossings_at_threshold: 0, expected_per_hour: 0.054792552993019265, collapse_of: increment}
  - {channel: "gyro_z.flat", threshold: 4.697351573122441, level: 3.914459644268701, method: tail, mean: 1.551785224026067, stddev: 0.35392551827102353, max_statistic: 4.559419553030755, crossings_at_threshold: 0, expected_per_hour: 0.013593418148285793, collapse_of: increment}
  - {channel: "acc_x.flat", threshold: 3.3658764937802164, level: 2.8048970781501805, method: tail, mean: 1.200370140970544, stddev: 0.24059030498538467, max_statistic: 2.8501723657104576, crossings_at_threshold: 0, expected_per_hour: 0.014726159503062332, collapse_of: increment}
  - {channel: "acc_y.flat", threshold: 4.1000394690538755, level: 3.4166995575448964, method: tail, mean: 1.5120106733240242, stddev: 0.3146563966750295, max_statistic: 3.3904212048080336, crossings_at_threshold: 0, expected_per_hour: 0.0036360123033431255, collapse_of: increment}
  - {channel: "acc_z.flat", threshold: 14.87812442874184, level: 12.398437023951534, method: tail, mean: 3.1225401721149275, stddev: 1.289233310387275, max_statistic: 12.147067174250186, crossings_at_threshold: 0, expected_per_hour: 0.10913632017947883, collapse_of: increment}
  - {channel: "mag_x.flat", threshold: 5.596583761527955, level: 4.663819801273296, method: tail, mean: 1.233976214838977, stddev: 0.3558695899208417, max_statistic: 4.716968744877527, crossings_at_threshold: 0, expected_per_hour: 0.11749933389552773, collapse_of: increment}
  - {channel: "mag_y.flat", threshold: 5.342929444866337, level: 4.452441204055281, method: tail, mean: 1.2407551270518424, stddev: 0.36725030239952927, max_statistic: 4.448422332944491, crossings_at_threshold: 0, expected_per_hour: 0.09050533281187077, collapse_of: increment}
  - {channel: "mag_z.flat", threshold: 5.17802863286244, level: 4.3150238607187, method: tail, mean: 1.1918107021638649, stddev: 0.3555775287474418, max_statistic: 4.043904863716856, crossings_at_threshold: 0, expected_per_hour: 0.08716110281198552, collapse_of: increment}
  - {channel: "gps_x.flat", threshold: 15.935255066906358, level: 13.279379222421966, method: tail, mean: 3.103034093593589, stddev: 1.2235826686512574, max_statistic: 13.357089416001218, crossings_at_threshold: 0, expected_per_hour: 0.15264301122461219, collapse_of: increment}
  - {channel: "gps_y.flat", threshold: 18.411374576164743, level: 15.342812146803954, method: tail, mean: 2.821199319492258, stddev: 1.018879870895226, max_statistic: 15.71608444993223, crossings_at_threshold: 0, expected_per_hour: 0.04961288592347554, collapse_of: increment}
  - {channel: "gps_z.flat", threshold: 11.715170078545997, level: 9.762641732121665, method: tail, mean: 2.446548098845253, stddev: 0.8293383790129852, max_statistic: 10.946112632559524, crossings_at_threshold: 0, expected_per_hour: 0.06954826744216133, collapse_of: increment}
