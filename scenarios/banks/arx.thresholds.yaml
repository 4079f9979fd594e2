format_version: 1
structure: dedicated
detector: {type: threshold, persistence: 1, cusum_drift: 0.5, glr_window: 50}
false_alarms_per_hour: 1
margin: 1.2
min_tail_events: 5
hours: 1.105611111111111
runs: 20
channels:
  - {channel: "gyro_x", threshold: 32.28035592732684, level: 26.900296606105698, method: tail, mean: 1.0638423618105781, stddev: 1.519543294286749, max_statistic: 32.262121360678066, crossings_at_threshold: 0, expected_per_hour: 0.12586411621027668}
  - {channel: "gyro_y", threshold: 70.7913081992853, level: 58.992756832737754, method: tail, mean: 1.0308806197257154, stddev: 1.5477621483117627, max_statistic: 74.75422976874344, crossings_at_threshold: 1, expected_per_hour: 0.19235776695690293}
  - {channel: "gyro_z", threshold: 56.63965227374916, level: 47.199710228124296, method: tail, mean: 0.990572864606262, stddev: 1.443745028482174, max_statistic: 58.4341455472343, crossings_at_threshold: 1, expected_per_hour: 0.1230958462983906}
  - {channel: "acc_x", threshold: 26.45325981689571, level: 22.044383180746426, method: tail, mean: 0.998313036515347, stddev: 1.4147756769170952, max_statistic: 21.149535592509995, crossings_at_threshold: 0, expected_per_hour: 0.10645628918189848}
  - {channel: "acc_y", threshold: 34.0178815122199, level: 28.348234593516587, method: tail, mean: 0.9916834398956907, stddev: 1.4333101352726925, max_statistic: 28.095296525322677, crossings_at_threshold: 0, expected_per_hour: 0.17929996497423342}
  - {channel: "acc_z", threshold: 42.7828165338159, level: 35.65234711151325, method: tail, mean: 0.9709859693331313, stddev: 1.5394234972845997, max_statistic: 44.51880108176442, crossings_at_threshold: 1, expected_per_hour: 0.16893227699590865}
  - {channel: "mag_x", threshold: 24.39697734645275, level: 20.330814455377293, method: tail, mean: 1.008724112067227, stddev: 1.4272531208241517, max_statistic: 20.622691962102444, crossings_at_threshold: 0, expected_per_hour: 0.04491408010243078}
  - {channel: "mag_y", threshold: 33.75309069116556, level: 28.1275755759713, method: tail, mean: 1.012425054956953, stddev: 1.4826983567991754, max_statistic: 32.31605104523888, crossings_at_threshold: 0, expected_per_hour: 0.1538050935427291}
  - {channel: "mag_z", threshold: 23.413316675902315, level: 19.511097229918597, method: tail, mean: 1.006695698847952, stddev: 1.4257697625515393, max_statistic: 18.844331386073254, crossings_at_threshold: 0, expected_per_hour: 0.06950080619150645}
  - {channel: "gps_x", threshold: 32.56685808922016, level: 27.139048407683468, method: tail, mean: 1.0383684121252759, stddev: 1.5921693842258182, max_statistic: 29.4298544037133, crossings_at_threshold: 0, expected_per_hour: 0.17377252726246473}
  - {channel: "gps_y", threshold: 35.52383414343494, level: 29.60319511952912, method: tail, mean: 1.0283483274582765, stddev: 1.6171860170680723, max_statistic: 28.4378825158951, crossings_at_threshold: 0, expected_per_hour: 0.22928600504818147}
  - {channel: "gps_z", threshold: 70.91998036813403, level: 59.0999836401117, method: tail, mean: 1.0195517846308153, stddev: 2.097589909981362, max_statistic: 55.484044437894646, crossings_at_threshold: 0, expected_per_hour: 0.2844621796839471}
  - {channel: "gyro_x.flat", threshold: 3.7864942402965602, level: 3.1554118669138003, method: tail, mean: 1.3004496672672559, stddev: 0.2596791561426424, max_statistic: 3.2115797552744447, crossings_at_threshold: 0, expected_per_hour: 0.017390867075209423, collapse_of: increment}
  - {channel: "gyro_y.flat", threshold: 4.1599829531633405, level: 3.466652460969451, method: tail, mean: 1.3937818505805897, stddev: 0.2841288616361315, max_statistic: 3.3229193032905058, crossings_at_threshold: 0, expected_per_hour: 0.0547925529930198, collapse_of: increment}
  - {channel: "gyro_z.flat", threshold: 4.415479873870819, level: 3.679566561559016, method: tail, mean: 1.4586680001689312, stddev: 0.3326876812283473, max_statistic: 4.285824673659278, crossings_at_threshold: 0, expected_per_hour: 0.013593418148285429, collapse_of: increment}
  - {channel: "acc_x.flat", threshold: 3.3013483932671774, level: 2.7511236610559813, method: tail, mean: 1.177357530361697, stddev: 0.23597788518494062, max_statistic: 2.7955309642110557, crossings_at_threshold: 0, expected_per_hour: 0.01472615950306211, collapse_of: increment}
  - {channel: "acc_y.flat", threshold: 3.937543101911945, level: 3.2812859182599543, method: tail, mean: 1.4520853376413954, stddev: 0.30218565785769524, max_statistic: 3.2560490522908263, crossings_at_threshold: 0, expected_per_hour: 0.0036360123033431636, collapse_of: increment}
  - {channel: "acc_z.flat", threshold: 14.817695477746318, level: 12.348079564788598, method: tail, mean: 3.109857671175658, stddev: 1.2839969637693616, max_statistic: 12.09773067820678, crossings_at_threshold: 0, expected_per_hour: 0.10913632017947844, collapse_of: increment}
  - {channel: "mag_x.flat", threshold: 5.326179761012576, level: 4.438483134177147, method: tail, mean: 1.1743555392174374, stddev: 0.3386754291848358, max_statistic: 4.4890641385552135, crossings_at_threshold: 0, expected_per_hour: 0.11749933389552839, collapse_of: increment}
  - {channel: "mag_y.flat", threshold: 5.280364463784748, level: 4.400303719820624, method: tail, mean: 1.2262260523463102, stddev: 0.36294985103482513, max_statistic: 4.396331909146928, crossings_at_threshold: 0, expected_per_hour: 0.0905053328118703, collapse_of: increment}
  - {channel: "mag_z.flat", threshold: 5.069534641182185, level: 4.224612200985154, method: tail, mean: 1.1668389784492645, stddev: 0.3481271980952566, max_statistic: 3.9591738952831594, crossings_at_threshold: 0, expected_per_hour: 0.08716110281198654, collapse_of: increment}
  - {channel: "gps_x.flat", threshold: 12.599211916202721, level: 10.499343263502269, method: tail, mean: 2.453414392442421, stddev: 0.967425828742456, max_statistic: 10.560784840235314, crossings_at_threshold: 0, expected_per_hour: 0.15264301122461274, collapse_of: increment}
  - {channel: "gps_y.flat", threshold: 17.01481733699046, level: 14.179014447492051, method: tail, mean: 2.60720300343811, stddev: 0.9415948179160275, max_statistic: 14.523972941949463, crossings_at_threshold: 0, expected_per_hour: 0.049612885923475146, collapse_of: increment}
  - {channel: "gps_z.flat", threshold: 11.654461124222989, level: 9.71205093685249, method: tail, mean: 2.4338698896700874, stddev: 0.825040680776885, max_statistic: 10.88938899582449, crossings_at_threshold: 0, expected_per_hour: 0.06954826744216171, collapse_of: increment}
