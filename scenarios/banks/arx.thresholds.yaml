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
  - {channel: "gyro_y", threshold: 67.44177016661067, level: 56.20147513884222, method: tail, mean: 1.0308806197257154, stddev: 1.5477621483117627, max_statistic: 74.75422976874344, crossings_at_threshold: 1, expected_per_hour: 0.2808432691396719}
  - {channel: "gyro_z", threshold: 51.09871489219179, level: 42.58226241015983, method: tail, mean: 0.990572864606262, stddev: 1.443745028482174, max_statistic: 58.4341455472343, crossings_at_threshold: 1, expected_per_hour: 0.28108522470334985}
  - {channel: "acc_x", threshold: 26.45325981689571, level: 22.044383180746426, method: tail, mean: 0.998313036515347, stddev: 1.4147756769170952, max_statistic: 21.149535592509995, crossings_at_threshold: 0, expected_per_hour: 0.10645628918189848}
  - {channel: "acc_y", threshold: 34.0178815122199, level: 28.348234593516587, method: tail, mean: 0.9916834398956907, stddev: 1.4333101352726925, max_statistic: 28.095296525322677, crossings_at_threshold: 0, expected_per_hour: 0.17929996497423342}
  - {channel: "acc_z", threshold: 42.7828165338159, level: 35.65234711151325, method: tail, mean: 0.9709859693331313, stddev: 1.5394234972845997, max_statistic: 44.51880108176442, crossings_at_threshold: 1, expected_per_hour: 0.16893227699590865}
  - {channel: "mag_x", threshold: 23.441925360209748, level: 19.53493780017479, method: tail, mean: 1.008724112067227, stddev: 1.4272531208241517, max_statistic: 20.622691962102444, crossings_at_threshold: 0, expected_per_hour: 0.08262195077007047}
  - {channel: "mag_y", threshold: 33.75309069116556, level: 28.1275755759713, method: tail, mean: 1.012425054956953, stddev: 1.4826983567991754, max_statistic: 32.31605104523888, crossings_at_threshold: 0, expected_per_hour: 0.1538050935427291}
  - {channel: "mag_z", threshold: 23.413316675902315, level: 19.511097229918597, method: tail, mean: 1.006695698847952, stddev: 1.4257697625515393, max_statistic: 18.844331386073254, crossings_at_threshold: 0, expected_per_hour: 0.06950080619150645}
  - {channel: "gps_x", threshold: 32.56685808922016, level: 27.139048407683468, method: tail, mean: 1.0383684121252759, stddev: 1.5921693842258182, max_statistic: 29.4298544037133, crossings_at_threshold: 0, expected_per_hour: 0.17377252726246473}
  - {channel: "gps_y", threshold: 35.52383414343494, level: 29.60319511952912, method: tail, mean: 1.0283483274582765, stddev: 1.6171860170680723, max_statistic: 28.4378825158951, crossings_at_threshold: 0, expected_per_hour: 0.22928600504818147}
  - {channel: "gps_z", threshold: 70.91998036813403, level: 59.0999836401117, method: tail, mean: 1.0195517846308153, stddev: 2.097589909981362, max_statistic: 55.484044437894646, crossings_at_threshold: 0, expected_per_hour: 0.2844621796839471}
  - {channel: "gyro_x.flat", threshold: 2.4873903722738198, level: 2.072825310228183, method: tail, mean: 0.9672774285523941, stddev: 0.1651149193165877, max_statistic: 2.085595987065072, crossings_at_threshold: 0, expected_per_hour: 0.04298267180231605}
  - {channel: "gyro_y.flat", threshold: 2.335459836313167, level: 1.9462165302609726, method: tail, mean: 1.0099572392927911, stddev: 0.18429809782238402, max_statistic: 1.9829193268086054, crossings_at_threshold: 0, expected_per_hour: 0.000897685996645254}
  - {channel: "gyro_z.flat", threshold: 2.546157186787259, level: 2.1217976556560494, method: tail, mean: 1.044148229512502, stddev: 0.17790178549415145, max_statistic: 2.1128950176379413, crossings_at_threshold: 0, expected_per_hour: 0.023765557693086015}
  - {channel: "acc_x.flat", threshold: 2.4463480976961076, level: 2.0386234147467563, method: tail, mean: 1.0237046559589162, stddev: 0.15288455720937832, max_statistic: 1.9782893347076438, crossings_at_threshold: 0, expected_per_hour: 0.014254943779231866}
  - {channel: "acc_y.flat", threshold: 2.545667893748256, level: 2.1213899114568804, method: tail, mean: 1.0500359736928275, stddev: 0.20347955953931, max_statistic: 2.194753313375868, crossings_at_threshold: 0, expected_per_hour: 0.007237326649462924}
  - {channel: "acc_z.flat", threshold: 5.873550372792532, level: 4.894625310660444, method: tail, mean: 1.2052930541534033, stddev: 0.4844937367757587, max_statistic: 4.697631632246811, crossings_at_threshold: 0, expected_per_hour: 0.08932296220839639}
  - {channel: "mag_x.flat", threshold: 3.2317805016525596, level: 2.6931504180437997, method: tail, mean: 1.033548630354885, stddev: 0.21510873486930351, max_statistic: 2.6036278374512962, crossings_at_threshold: 0, expected_per_hour: 0.054136856399414256}
  - {channel: "mag_y.flat", threshold: 3.447921774683653, level: 2.873268145569711, method: tail, mean: 1.05533092363766, stddev: 0.24629509591150267, max_statistic: 3.1984526983313435, crossings_at_threshold: 0, expected_per_hour: 0.07594715500894464}
  - {channel: "mag_z.flat", threshold: 3.3608521358482437, level: 2.8007101132068697, method: tail, mean: 1.0385782029629103, stddev: 0.22636933571504364, max_statistic: 2.690747876814632, crossings_at_threshold: 0, expected_per_hour: 0.05672900000872254}
  - {channel: "gps_x.flat", threshold: 4.1624283828455315, level: 3.468690319037943, method: tail, mean: 1.079990884713232, stddev: 0.35824013613410105, max_statistic: 3.4316779098392165, crossings_at_threshold: 0, expected_per_hour: 0.0748471068821232}
  - {channel: "gps_y.flat", threshold: 4.635106575266915, level: 3.86258881272243, method: tail, mean: 1.1101555722410223, stddev: 0.37836184360500574, max_statistic: 5.121667000555555, crossings_at_threshold: 1, expected_per_hour: 0.12249948901794071}
  - {channel: "gps_z.flat", threshold: 4.974236073853941, level: 4.1451967282116176, method: tail, mean: 1.2473149347269443, stddev: 0.4551265899085812, max_statistic: 4.81865555110383, crossings_at_threshold: 0, expected_per_hour: 0.09146650730178417}
