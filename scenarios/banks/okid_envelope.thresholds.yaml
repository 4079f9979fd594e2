format_version: 1
structure: dedicated
detector: {type: threshold, persistence: 1, cusum_drift: 0.5, glr_window: 50}
false_alarms_per_hour: 1
margin: 1.2
min_tail_events: 5
hours: 0.3733777777777778
runs: 16
channels:
  - {channel: "gyro_x", threshold: 30.61568312305564, level: 25.513069269213034, method: tail, mean: 1.034359665186008, stddev: 1.463378089840948, max_statistic: 25.513069269213034, crossings_at_threshold: 0, expected_per_hour: 0.01171636611473854}
  - {channel: "gyro_y", threshold: 31.53232538203528, level: 26.276937818362732, method: tail, mean: 1.0699461351279447, stddev: 1.6099119203671295, max_statistic: 23.212903024123623, crossings_at_threshold: 0, expected_per_hour: 0.07935428652606033}
  - {channel: "gyro_z", threshold: 31.780946793615595, level: 26.484122328012997, method: tail, mean: 0.9087160937300783, stddev: 1.3782645767749844, max_statistic: 22.61604263741474, crossings_at_threshold: 0, expected_per_hour: 0.12581222318957413}
  - {channel: "acc_x", threshold: 37.61987374618866, level: 31.349894788490552, method: tail, mean: 1.0751059966443368, stddev: 1.913768640442857, max_statistic: 28.975477368820073, crossings_at_threshold: 0, expected_per_hour: 0.09456604358987088}
  - {channel: "acc_y", threshold: 39.53723364306988, level: 32.94769470255824, method: tail, mean: 0.9871075353298691, stddev: 1.4624850464876478, max_statistic: 30.28010051457324, crossings_at_threshold: 0, expected_per_hour: 0.16741624977060843}
  - {channel: "acc_z", threshold: 51.06461740757227, level: 42.55384783964356, method: tail, mean: 0.9914642874621712, stddev: 1.816496719236248, max_statistic: 38.52711938442804, crossings_at_threshold: 0, expected_per_hour: 0.14220850848136024}
  - {channel: "mag_x", threshold: 25.220474161286806, level: 21.017061801072337, method: tail, mean: 1.0194176219431024, stddev: 1.4426451584970492, max_statistic: 18.705308331459243, crossings_at_threshold: 0, expected_per_hour: 0.11399799399352004}
  - {channel: "mag_y", threshold: 26.784894631119666, level: 22.320745525933056, method: tail, mean: 0.9968293323580357, stddev: 1.4362112428208706, max_statistic: 19.161203166089575, crossings_at_threshold: 0, expected_per_hour: 0.10876575928068716}
  - {channel: "mag_z", threshold: 27.42004764998946, level: 22.85003970832455, method: tail, mean: 1.0062556694743752, stddev: 1.4218520217515214, max_statistic: 18.38199052860209, crossings_at_threshold: 0, expected_per_hour: 0.15915208545995904}
  - {channel: "gps_x", threshold: 4.598385441468033, level: 3.831987867890028, method: tail, mean: 1.0007006858331493, stddev: 1.0541354535045429, max_statistic: 3.8072083990587067, crossings_at_threshold: 0, expected_per_hour: 1.801816880464917e-17}
  - {channel: "gps_y", threshold: 48.472046370049604, level: 40.39337197504134, method: tail, mean: 0.8242013950977534, stddev: 1.732530333961629, max_statistic: 36.08160050147315, crossings_at_threshold: 0, expected_per_hour: 0.27745155346479494}
  - {channel: "gps_z", threshold: 16.38404984493751, level: 13.65337487078126, method: tail, mean: 1.001452841855609, stddev: 1.7894146402745095, max_statistic: 12.863252067499033, crossings_at_threshold: 0, expected_per_hour: 0.03831563436509213}
  - {channel: "gyro_x.flat", threshold: 22.363723875448308, level: 18.63643656287359, method: tail, mean: 7.205166635394924, stddev: 1.459476102316308, max_statistic: 17.183714353327158, crossings_at_threshold: 0, expected_per_hour: 0.06190387122999927, collapse_of: increment}
  - {channel: "gyro_y.flat", threshold: 6.773759010337832, level: 5.644799175281527, method: tail, mean: 2.3036517524664397, stddev: 0.4823686600502419, max_statistic: 5.202454987247957, crossings_at_threshold: 0, expected_per_hour: 0.035529851643546266, collapse_of: increment}
  - {channel: "gyro_z.flat", threshold: 25.903901125036626, level: 21.586584270863856, method: tail, mean: 9.60727419373282, stddev: 2.5510770031403984, max_statistic: 20.72664653481584, crossings_at_threshold: 0, expected_per_hour: 0.0071186533345283425, collapse_of: increment}
  - {channel: "acc_x.flat", threshold: 13.24542737128396, level: 11.037856142736633, method: tail, mean: 5.278783454689001, stddev: 1.06756091853316, max_statistic: 10.693422417456674, crossings_at_threshold: 0, expected_per_hour: 0.0032198763491523537, collapse_of: increment}
  - {channel: "acc_y.flat", threshold: 5.433641340286839, level: 4.528034450239033, method: tail, mean: 1.6887665353471006, stddev: 0.38942029475576795, max_statistic: 3.962788838638482, crossings_at_threshold: 0, expected_per_hour: 0.05181115932156595, collapse_of: increment}
  - {channel: "acc_z.flat", threshold: 25.76850740231433, level: 21.473756168595276, method: tail, mean: 4.032877978031295, stddev: 2.6382876519482252, max_statistic: 20.860886233449396, crossings_at_threshold: 0, expected_per_hour: 0.09528656394033069, collapse_of: increment}
  - {channel: "mag_x.flat", threshold: 6.400911101543945, level: 5.334092584619954, method: tail, mean: 1.4010455340266466, stddev: 0.40319102562583037, max_statistic: 5.334092584619954, crossings_at_threshold: 0, expected_per_hour: 0.007829741592609525, collapse_of: increment}
  - {channel: "mag_y.flat", threshold: 6.2743367574192295, level: 5.228613964516025, method: tail, mean: 1.343104900286236, stddev: 0.39262157594459557, max_statistic: 5.228613964516025, crossings_at_threshold: 0, expected_per_hour: 0.0064250741418626234, collapse_of: increment}
  - {channel: "mag_z.flat", threshold: 5.3072730043111855, level: 4.422727503592655, method: tail, mean: 1.3667338330119905, stddev: 0.41124167233280473, max_statistic: 4.260339326327899, crossings_at_threshold: 0, expected_per_hour: 0.04322768314822308, collapse_of: increment}
  - {channel: "gps_x.flat", threshold: 397298.5321916645, level: 331082.1101597204, method: tail, mean: 51387.35512538139, stddev: 37793.74224653817, max_statistic: 276909.9755296077, crossings_at_threshold: 0, expected_per_hour: 0.19280263313648932, collapse_of: increment}
  - {channel: "gps_y.flat", threshold: 138.59796519285857, level: 115.49830432738214, method: tail, mean: 29.17800639210437, stddev: 10.169075774151844, max_statistic: 103.9168288682756, crossings_at_threshold: 0, expected_per_hour: 0.15336837628041766, collapse_of: increment}
  - {channel: "gps_z.flat", threshold: 283.7581896722999, level: 236.46515806024993, method: tail, mean: 52.20597430282257, stddev: 18.35914394628724, max_statistic: 236.46515806024993, crossings_at_threshold: 0, expected_per_hour: 0.0992128208964088, collapse_of: increment}
