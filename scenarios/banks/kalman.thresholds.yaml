format_version: 1
structure: dedicated
detector: {type: threshold, persistence: 1, cusum_drift: 0.5, glr_window: 50}
false_alarms_per_hour: 1
margin: 1.2
min_tail_events: 5
hours: 1.105611111111111
runs: 20
channels:
  - {channel: "gyro_x", threshold: 26.233657389395944, level: 21.861381157829953, method: tail, mean: 1.0078243902741502, stddev: 1.4263084276183269, max_statistic: 23.45515844449249, crossings_at_threshold: 0, expected_per_hour: 0.08121055898127232}
  - {channel: "gyro_y", threshold: 63.75435587618453, level: 53.12862989682045, method: tail, mean: 0.9785498628236609, stddev: 1.456909935141389, max_statistic: 66.10946930544686, crossings_at_threshold: 1, expected_per_hour: 0.3059556574379454}
  - {channel: "gyro_z", threshold: 64.37728636542408, level: 53.64773863785341, method: tail, mean: 1.0974061370759443, stddev: 1.6228154425561887, max_statistic: 79.28042817321543, crossings_at_threshold: 1, expected_per_hour: 0.28732090136189276}
  - {channel: "acc_x", threshold: 25.917231674917872, level: 21.59769306243156, method: tail, mean: 1.0406958417667522, stddev: 1.475915698740394, max_statistic: 21.025743720775587, crossings_at_threshold: 0, expected_per_hour: 0.07176839501613423}
  - {channel: "acc_y", threshold: 37.72186894698392, level: 31.434890789153265, method: tail, mean: 1.0813485267311016, stddev: 1.5676464516242836, max_statistic: 33.556727209489004, crossings_at_threshold: 0, expected_per_hour: 0.19661104042708685}
  - {channel: "acc_z", threshold: 59.12602957184341, level: 49.27169130986951, method: tail, mean: 1.3512923110621562, stddev: 2.1447035438440905, max_statistic: 60.27164490079476, crossings_at_threshold: 1, expected_per_hour: 0.16490318728075684}
  - {channel: "mag_x", threshold: 24.34749318344966, level: 20.28957765287472, method: tail, mean: 1.0398011733068975, stddev: 1.4737803182314524, max_statistic: 19.978216365271617, crossings_at_threshold: 0, expected_per_hour: 0.08468125409866661}
  - {channel: "mag_y", threshold: 29.021957667172494, level: 24.184964722643745, method: tail, mean: 1.1104207940118798, stddev: 1.576345121559924, max_statistic: 28.981895409724064, crossings_at_threshold: 0, expected_per_hour: 0.1415448908129401}
  - {channel: "mag_z", threshold: 24.93004756257966, level: 20.77503963548305, method: tail, mean: 1.0724915856129962, stddev: 1.5237619800039781, max_statistic: 23.328696508662485, crossings_at_threshold: 0, expected_per_hour: 0.06972844956707513}
  - {channel: "gps_x", threshold: 37.75100071562941, level: 31.459167263024508, method: tail, mean: 1.783703392239451, stddev: 2.6996109450526573, max_statistic: 30.973261288477733, crossings_at_threshold: 0, expected_per_hour: 0.10696305916300533}
  - {channel: "gps_y", threshold: 25.384630557805668, level: 21.15385879817139, method: tail, mean: 1.0712534508720672, stddev: 1.5335716343894599, max_statistic: 20.814933882285924, crossings_at_threshold: 0, expected_per_hour: 0.20167518110938776}
  - {channel: "gps_z", threshold: 21.64985065836685, level: 18.04154221530571, method: tail, mean: 1.0247186354637063, stddev: 1.4601946933495071, max_statistic: 24.74533862132438, crossings_at_threshold: 1, expected_per_hour: 0.14461963421895907}
  - {channel: "gyro_x.flat", threshold: 2.388564016852548, level: 1.9904700140437899, method: tail, mean: 1.0134812022832962, stddev: 0.1505199520826315, max_statistic: 2.1085421644908493, crossings_at_threshold: 0, expected_per_hour: 0.018983217295968125}
  - {channel: "gyro_y.flat", threshold: 2.448137380346108, level: 2.040114483621757, method: tail, mean: 1.0613324586362247, stddev: 0.18725475107574394, max_statistic: 2.1026660621878195, crossings_at_threshold: 0, expected_per_hour: 0.002744223955071898}
  - {channel: "gyro_z.flat", threshold: 2.249133346329794, level: 1.8742777886081616, method: tail, mean: 0.9499693808157275, stddev: 0.17534894959482022, max_statistic: 1.9624759550995479, crossings_at_threshold: 0, expected_per_hour: 0.009459906668767582}
  - {channel: "acc_x.flat", threshold: 2.4077279173449555, level: 2.0064399311207963, method: tail, mean: 0.9831020299860841, stddev: 0.15158216001399097, max_statistic: 1.9597045945681364, crossings_at_threshold: 0, expected_per_hour: 0.023145906717009723}
  - {channel: "acc_y.flat", threshold: 2.384045003809576, level: 1.9867041698413137, method: tail, mean: 0.9677096153567932, stddev: 0.19579310719696666, max_statistic: 2.0372328952047285, crossings_at_threshold: 0, expected_per_hour: 0.011801957268559229}
  - {channel: "acc_z.flat", threshold: 4.122760087536441, level: 3.4356334062803673, method: tail, mean: 0.8668833974907222, stddev: 0.3489970112957732, max_statistic: 3.3675033574180375, crossings_at_threshold: 0, expected_per_hour: 0.06607380805515883}
  - {channel: "mag_x.flat", threshold: 3.0056518306743487, level: 2.5047098588952905, method: tail, mean: 1.0130028863510194, stddev: 0.2244160468949255, max_statistic: 2.453070712421173, crossings_at_threshold: 0, expected_per_hour: 0.026106375146769497}
  - {channel: "mag_y.flat", threshold: 2.8982044413373385, level: 2.4151703677811156, method: tail, mean: 0.9582360032012042, stddev: 0.23253122135127055, max_statistic: 2.505264278186972, crossings_at_threshold: 0, expected_per_hour: 0.011976713642161713}
  - {channel: "mag_z.flat", threshold: 3.146827136938128, level: 2.62235594744844, method: tail, mean: 0.9923867588308379, stddev: 0.24084732392396888, max_statistic: 2.6462371876187194, crossings_at_threshold: 0, expected_per_hour: 0.04388916957481862}
  - {channel: "gps_x.flat", threshold: 3.780530423116259, level: 3.1504420192635494, method: tail, mean: 0.7733628560411439, stddev: 0.35148780674329577, max_statistic: 3.271670057664587, crossings_at_threshold: 0, expected_per_hour: 0.17792411937923622}
  - {channel: "gps_y.flat", threshold: 4.370629140123541, level: 3.6421909501029512, method: tail, mean: 1.015280915928747, stddev: 0.31578919355958107, max_statistic: 3.759795964245356, crossings_at_threshold: 0, expected_per_hour: 0.16264555941815353}
  - {channel: "gps_z.flat", threshold: 4.360310970322701, level: 3.6335924752689177, method: tail, mean: 1.0603699076675352, stddev: 0.3242074878940834, max_statistic: 4.362594130562321, crossings_at_threshold: 2, expected_per_hour: 0.1273677112501111}
