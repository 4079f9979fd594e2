format_version: 1
structure: dedicated
detector: {type: threshold, persistence: 1, cusum_drift: 0.5, glr_window: 50}
false_alarms_per_hour: 1
margin: 1.2
min_tail_events: 5
hours: 1.105611111111111
runs: 20
channels:
  - {channel: "gyro_x", threshold: 26.472241922900526, level: 22.060201602417106, method: tail, mean: 1.0078243902741502, stddev: 1.4263084276183269, max_statistic: 23.45515844449249, crossings_at_threshold: 0, expected_per_hour: 0.07081295089313938}
  - {channel: "gyro_y", threshold: 64.44170645062795, level: 53.70142204218996, method: tail, mean: 0.9785498628236609, stddev: 1.456909935141389, max_statistic: 66.10946930544686, crossings_at_threshold: 1, expected_per_hour: 0.2833916655462795}
  - {channel: "gyro_z", threshold: 71.97867732137783, level: 59.982231101148194, method: tail, mean: 1.0974061370759443, stddev: 1.6228154425561887, max_statistic: 79.28042817321543, crossings_at_threshold: 1, expected_per_hour: 0.11875319784051803}
  - {channel: "acc_x", threshold: 25.917231674917872, level: 21.59769306243156, method: tail, mean: 1.0406958417667522, stddev: 1.475915698740394, max_statistic: 21.025743720775587, crossings_at_threshold: 0, expected_per_hour: 0.07176839501613423}
  - {channel: "acc_y", threshold: 37.72186894698392, level: 31.434890789153265, method: tail, mean: 1.0813485267311016, stddev: 1.5676464516242836, max_statistic: 33.556727209489004, crossings_at_threshold: 0, expected_per_hour: 0.19661104042708685}
  - {channel: "acc_z", threshold: 59.12602957184341, level: 49.27169130986951, method: tail, mean: 1.3512923110621562, stddev: 2.1447035438440905, max_statistic: 60.27164490079476, crossings_at_threshold: 1, expected_per_hour: 0.16490318728075684}
  - {channel: "mag_x", threshold: 24.34749318344966, level: 20.28957765287472, method: tail, mean: 1.0398011733068975, stddev: 1.4737803182314524, max_statistic: 19.978216365271617, crossings_at_threshold: 0, expected_per_hour: 0.08468125409866661}
  - {channel: "mag_y", threshold: 29.021957667172494, level: 24.184964722643745, method: tail, mean: 1.1104207940118798, stddev: 1.576345121559924, max_statistic: 28.981895409724064, crossings_at_threshold: 0, expected_per_hour: 0.1415448908129401}
  - {channel: "mag_z", threshold: 24.93004756257966, level: 20.77503963548305, method: tail, mean: 1.0724915856129962, stddev: 1.5237619800039781, max_statistic: 23.328696508662485, crossings_at_threshold: 0, expected_per_hour: 0.06972844956707513}
  - {channel: "gps_x", threshold: 37.75100071562941, level: 31.459167263024508, method: tail, mean: 1.783703392239451, stddev: 2.6996109450526573, max_statistic: 30.973261288477733, crossings_at_threshold: 0, expected_per_hour: 0.10696305916300533}
  - {channel: "gps_y", threshold: 25.384630557805668, level: 21.15385879817139, method: tail, mean: 1.0712534508720672, stddev: 1.5335716343894599, max_statistic: 20.814933882285924, crossings_at_threshold: 0, expected_per_hour: 0.20167518110938776}
  - {channel: "gps_z", threshold: 23.51958898295178, level: 19.599657485793152, method: tail, mean: 1.0247186354637063, stddev: 1.4601946933495071, max_statistic: 24.74533862132438, crossings_at_threshold: 1, expected_per_hour: 0.05309789419346817}
  - {channel: "gyro_x.flat", threshold: 3.751369338408672, level: 3.1261411153405603, method: tail, mean: 1.2883862217489233, stddev: 0.2572702775599002, max_statistic: 3.181787969878701, crossings_at_threshold: 0, expected_per_hour: 0.017390867075209267, collapse_of: increment}
  - {channel: "gyro_y.flat", threshold: 4.320411654869865, level: 3.6003430457248875, method: tail, mean: 1.4475326989057484, stddev: 0.2950862200934366, max_statistic: 3.4510668547839702, crossings_at_threshold: 0, expected_per_hour: 0.05479255299302005, collapse_of: increment}
  - {channel: "gyro_z.flat", threshold: 4.115819571185764, level: 3.429849642654803, method: tail, mean: 1.3596742538642232, stddev: 0.3101095483629622, max_statistic: 3.9949635315750878, crossings_at_threshold: 0, expected_per_hour: 0.013593418148284827, collapse_of: increment}
  - {channel: "acc_x.flat", threshold: 3.1783116171249413, level: 2.6485930142707845, method: tail, mean: 1.1334790123602465, stddev: 0.22718330952333082, max_statistic: 2.6913453174784117, crossings_at_threshold: 0, expected_per_hour: 0.014726159503061704, collapse_of: increment}
  - {channel: "acc_y.flat", threshold: 3.6465826704269015, level: 3.038818892022418, method: tail, mean: 1.3447850832802983, stddev: 0.2798559799029089, max_statistic: 3.015446876601378, crossings_at_threshold: 0, expected_per_hour: 0.00363601230334297, collapse_of: increment}
  - {channel: "acc_z.flat", threshold: 10.620348138317068, level: 8.850290115264224, method: tail, mean: 2.2289411452747583, stddev: 0.9202844520765137, max_statistic: 8.67085652280499, crossings_at_threshold: 0, expected_per_hour: 0.10913632017947883, collapse_of: increment}
  - {channel: "mag_x.flat", threshold: 5.758354199851459, level: 4.798628499876216, method: tail, mean: 1.2696445585398362, stddev: 0.3661560757483093, max_statistic: 4.853313724946007, crossings_at_threshold: 0, expected_per_hour: 0.11749933389552891, collapse_of: increment}
  - {channel: "mag_y.flat", threshold: 6.605097478624692, level: 5.50424789885391, method: tail, mean: 1.533860524614756, stddev: 0.45400637822913437, max_statistic: 5.499279643945301, crossings_at_threshold: 0, expected_per_hour: 0.09050533281187119, collapse_of: increment}
  - {channel: "mag_z.flat", threshold: 5.383037356665185, level: 4.485864463887655, method: tail, mean: 1.2389969207788618, stddev: 0.3696555689734017, max_statistic: 4.204011312342657, crossings_at_threshold: 0, expected_per_hour: 0.08716110281198562, collapse_of: increment}
  - {channel: "gps_x.flat", threshold: 20.44289149548963, level: 17.035742912908024, method: tail, mean: 3.9807953506736498, stddev: 1.569699865234214, max_statistic: 17.135435139280556, crossings_at_threshold: 0, expected_per_hour: 0.15264301122461205, collapse_of: increment}
  - {channel: "gps_y.flat", threshold: 25.718460497073412, level: 21.432050414227845, method: tail, mean: 3.9408737762940143, stddev: 1.4232517839706214, max_statistic: 21.953466615008654, crossings_at_threshold: 0, expected_per_hour: 0.04961288592347558, collapse_of: increment}
  - {channel: "gps_z.flat", threshold: 31.776042887544534, level: 26.480035739620448, method: tail, mean: 6.635978546971653, stddev: 2.2494843628465713, max_statistic: 29.690063578425992, crossings_at_threshold: 0, expected_per_hour: 0.06954826744216164, collapse_of: increment}
