format_version: 1
structure: dedicated
detector: {type: threshold, persistence: 1, cusum_drift: 0.5, glr_window: 50}
false_alarms_per_hour: 1
margin: 1.2
min_tail_events: 5
hours: 1.105611111111111
runs: 20
channels:
  - {channel: "gyro_x", threshold: 27.257171598038372, level: 22.714309665031976, method: tail, mean: 1.1211284602370981, stddev: 1.5977453151630028, max_statistic: 21.816107823241836, crossings_at_threshold: 0, expected_per_hour: 0.07531133675235602}
  - {channel: "gyro_y", threshold: 33.00963993517482, level: 27.50803327931235, method: tail, mean: 1.1526429085516017, stddev: 1.6205007655951342, max_statistic: 29.16160805941691, crossings_at_threshold: 0, expected_per_hour: 0.13645339190689765}
  - {channel: "gyro_z", threshold: 45.258173214989576, level: 37.71514434582465, method: tail, mean: 0.9399948113800857, stddev: 1.4630446260787848, max_statistic: 47.52236148280737, crossings_at_threshold: 2, expected_per_hour: 0.232851132825468}
  - {channel: "acc_x", threshold: 26.745402809286894, level: 22.287835674405745, method: tail, mean: 1.0986598374046221, stddev: 1.5539894573004627, max_statistic: 22.57033397157652, crossings_at_threshold: 0, expected_per_hour: 0.05993176339782342}
  - {channel: "acc_y", threshold: 38.00947333995336, level: 31.6745611166278, method: tail, mean: 1.0025005238613198, stddev: 1.5953411635012706, max_statistic: 29.336297211456642, crossings_at_threshold: 0, expected_per_hour: 0.08220201606853976}
  - {channel: "acc_z", threshold: 43.182870501311946, level: 35.98572541775996, method: tail, mean: 0.9708376864101981, stddev: 1.5392221444657714, max_statistic: 45.011594992391714, crossings_at_threshold: 1, expected_per_hour: 0.17268589405213275}
  - {channel: "mag_x", threshold: 24.776271278719133, level: 20.646892732265943, method: tail, mean: 0.9989473655862603, stddev: 1.4159508632230622, max_statistic: 20.10759237489195, crossings_at_threshold: 0, expected_per_hour: 0.10889051011560454}
  - {channel: "mag_y", threshold: 34.350351732372964, level: 28.625293110310807, method: tail, mean: 1.0130507005788223, stddev: 1.4837343448240525, max_statistic: 32.12541581764288, crossings_at_threshold: 0, expected_per_hour: 0.16743690341837633}
  - {channel: "mag_z", threshold: 22.475084645884852, level: 18.729237204904045, method: tail, mean: 0.9942062749566353, stddev: 1.4090938149314498, max_statistic: 19.418850414117664, crossings_at_threshold: 0, expected_per_hour: 0.05544880595230375}
  - {channel: "gps_x", threshold: 32.7083868082622, level: 27.256989006885167, method: tail, mean: 1.04315054365241, stddev: 1.5916363785250254, max_statistic: 26.284433635946442, crossings_at_threshold: 0, expected_per_hour: 0.19541824966900714}
  - {channel: "gps_y", threshold: 18.670918926516038, level: 15.55909910543003, method: tail, mean: 0.7755623937141105, stddev: 1.2591973601363995, max_statistic: 17.874625686967853, crossings_at_threshold: 0, expected_per_hour: 0.10722971689566364}
  - {channel: "gps_z", threshold: 51.29952270168843, level: 42.749602251407026, method: tail, mean: 1.036028836552037, stddev: 1.9204436803865927, max_statistic: 41.04829000840906, crossings_at_threshold: 0, expected_per_hour: 0.27497123029758974}
  - {channel: "gyro_x.flat", threshold: 5.189184332306615, level: 4.32432027692218, method: tail, mean: 1.2011235104339903, stddev: 0.6022173329381362, max_statistic: 4.2735097022697355, crossings_at_threshold: 0, expected_per_hour: 0.039769224359200536}
  - {channel: "gyro_y.flat", threshold: 3.386161415200695, level: 2.821801179333913, method: tail, mean: 1.0276132724242997, stddev: 0.3481967925353845, max_statistic: 2.6438979969161536, crossings_at_threshold: 0, expected_per_hour: 0.0562166488289586}
  - {channel: "gyro_z.flat", threshold: 5.004409796187782, level: 4.170341496823152, method: tail, mean: 1.523496428150498, stddev: 0.6768419173695908, max_statistic: 4.672383484236113, crossings_at_threshold: 0, expected_per_hour: 0.014402307138370832}
  - {channel: "acc_x.flat", threshold: 2.370949728742176, level: 1.97579144061848, method: tail, mean: 0.9507940375866711, stddev: 0.18987478818930342, max_statistic: 1.9402931305452735, crossings_at_threshold: 0, expected_per_hour: 0.01317059076116277}
  - {channel: "acc_y.flat", threshold: 7.419571754912122, level: 6.182976462426768, method: tail, mean: 1.7819314033385598, stddev: 1.056984566734811, max_statistic: 6.673448055124847, crossings_at_threshold: 0, expected_per_hour: 0.01070220111955643}
  - {channel: "acc_z.flat", threshold: 5.804411980028622, level: 4.837009983357185, method: tail, mean: 1.2053065762310133, stddev: 0.4842531619692821, max_statistic: 4.691809335779377, crossings_at_threshold: 0, expected_per_hour: 0.07899742681985006}
  - {channel: "mag_x.flat", threshold: 3.4155612964156963, level: 2.8463010803464135, method: tail, mean: 1.0479455427994275, stddev: 0.22496187887768573, max_statistic: 2.6590068746043602, crossings_at_threshold: 0, expected_per_hour: 0.07858805745619904}
  - {channel: "mag_y.flat", threshold: 3.4309370702150805, level: 2.859114225179234, method: tail, mean: 1.0548256704908883, stddev: 0.24610401746186278, max_statistic: 3.2051043495288134, crossings_at_threshold: 0, expected_per_hour: 0.07363674889188801}
  - {channel: "mag_z.flat", threshold: 3.5037036579356005, level: 2.919753048279667, method: tail, mean: 1.0545264522172497, stddev: 0.23529544595063584, max_statistic: 2.7985641396720493, crossings_at_threshold: 0, expected_per_hour: 0.06160577404685373}
  - {channel: "gps_x.flat", threshold: 4.457910369983107, level: 3.7149253083192564, method: tail, mean: 1.0786684489132223, stddev: 0.361580685278734, max_statistic: 3.386375778020602, crossings_at_threshold: 0, expected_per_hour: 0.13357176371743587}
  - {channel: "gps_y.flat", threshold: 14.489883289807972, level: 12.074902741506644, method: tail, mean: 2.3392426718107897, stddev: 1.5085039918163639, max_statistic: 14.09353943709431, crossings_at_threshold: 0, expected_per_hour: 0.14804934133012093}
  - {channel: "gps_z.flat", threshold: 6.118819190059964, level: 5.099015991716637, method: tail, mean: 1.2851880365323827, stddev: 0.551974709979666, max_statistic: 6.181673276415998, crossings_at_threshold: 1, expected_per_hour: 0.16439467972392158}
