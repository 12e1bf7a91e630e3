-- The schema of an ncsmac result store (docs/results-store.md), as ncsmac writes it:
-- make_synthetic_stores.py builds its stores from this file. Written by
--   tests/tools/store_schema.py dump STORE > tests/tools/result_store_schema.sql
-- from a store ncsmac made; CTest tools.synthetic_store_schema_is_ncsmacs checks it.
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE experiment (
  id INTEGER PRIMARY KEY CHECK (id = 1), name TEXT, description TEXT, file TEXT,
  scenario_text TEXT, overrides TEXT, scenario_hash TEXT NOT NULL, seed INTEGER,
  software_version TEXT, created_utc TEXT);
CREATE TABLE points (
  point_id INTEGER PRIMARY KEY, label TEXT NOT NULL, protocol TEXT, metric TEXT, loops INTEGER,
  preset TEXT, repetitions INTEGER, divergence_threshold REAL, status TEXT NOT NULL, error TEXT);
CREATE TABLE point_parameters (
  point_id INTEGER NOT NULL, key TEXT NOT NULL, value TEXT, PRIMARY KEY (point_id, key));
CREATE TABLE kpis (
  table_name TEXT NOT NULL, name TEXT NOT NULL, unit TEXT NOT NULL, meaning TEXT NOT NULL,
  PRIMARY KEY (table_name, name));
CREATE TABLE protocols (
  name TEXT PRIMARY KEY, label TEXT NOT NULL, mechanism TEXT NOT NULL, scheduled INTEGER NOT NULL,
  policy TEXT NOT NULL, description TEXT NOT NULL);
CREATE TABLE loop_classes (
  point_id INTEGER NOT NULL, class TEXT NOT NULL, state_dimension INTEGER,
  input_dimension INTEGER, spectral_radius REAL, noise_trace REAL, PRIMARY KEY (point_id, class));
CREATE TABLE error_model (
  point_id INTEGER NOT NULL, class TEXT NOT NULL, age INTEGER NOT NULL, mse REAL, nmse REAL,
  PRIMARY KEY (point_id, class, age));
CREATE TABLE theory (
  point_id INTEGER NOT NULL, quantity TEXT NOT NULL, value REAL, PRIMARY KEY (point_id, quantity));
CREATE TABLE traces (
  point_id INTEGER NOT NULL, repetition INTEGER NOT NULL, loop INTEGER NOT NULL,
  first_step INTEGER, steps INTEGER, state_dimension INTEGER, input_dimension INTEGER,
  age BLOB, state BLOB, estimate BLOB, input BLOB, PRIMARY KEY (point_id, repetition, loop));
CREATE TABLE repetitions (
  point_id INTEGER NOT NULL, repetition INTEGER NOT NULL, divergence TEXT, mean_aoi REAL, mean_mse REAL, mean_nmse REAL, mean_estimation_error_sq REAL, mean_lqg_cost REAL, max_aoi INTEGER, transmissions INTEGER, deliveries INTEGER, collisions INTEGER, poll_round_trips INTEGER, mean_poll_round_trip_ms REAL, max_poll_round_trip_ms REAL, poll_timeouts INTEGER, late_poll_answers INTEGER, diverged INTEGER, steps_simulated INTEGER, PRIMARY KEY (point_id, repetition));
CREATE TABLE loop_results (
  point_id INTEGER NOT NULL, repetition INTEGER NOT NULL, loop INTEGER NOT NULL, class TEXT, mean_aoi REAL, mean_mse REAL, mean_nmse REAL, mean_estimation_error_sq REAL, mean_lqg_cost REAL, max_aoi INTEGER, transmissions INTEGER, deliveries INTEGER, collisions INTEGER, link_losses INTEGER, half_duplex_losses INTEGER, delivery_share REAL, PRIMARY KEY (point_id, repetition, loop));
INSERT INTO meta VALUES ('schema_version', '3');
INSERT INTO kpis VALUES ('repetitions', 'mean_aoi', 'steps', 'mean age of information Δ[t] over the evaluation window (paper eqs. meanAoI, simAoI)');
INSERT INTO kpis VALUES ('repetitions', 'mean_mse', 'state²', 'mean MSE(Δ[t]) = tr Σ_e(Δ[t]) of the estimate at its AoI (paper eqs. mse, simMSE)');
INSERT INTO kpis VALUES ('repetitions', 'mean_nmse', '1', 'mean nMSE(Δ[t]), the MSE normalised by tr Σ (paper eq. normalizedMSE)');
INSERT INTO kpis VALUES ('repetitions', 'mean_estimation_error_sq', 'state²', 'mean squared estimation error ‖x[t] − x̂[t]‖² the run produced');
INSERT INTO kpis VALUES ('repetitions', 'mean_lqg_cost', 'xᵀQx', 'mean LQG stage cost x[t]ᵀQx[t] + u[t]ᵀRu[t] (paper eq. simLQG)');
INSERT INTO kpis VALUES ('repetitions', 'max_aoi', 'steps', 'largest age of information Δ[t] in the evaluation window');
INSERT INTO kpis VALUES ('repetitions', 'transmissions', 'frames', 'frames put on the air over the whole run, the GW''s included');
INSERT INTO kpis VALUES ('repetitions', 'deliveries', 'frames', 'data frames the GW received over the whole run');
INSERT INTO kpis VALUES ('repetitions', 'collisions', 'frames', 'data frames lost to a collision at the GW over the whole run');
INSERT INTO kpis VALUES ('repetitions', 'poll_round_trips', 'round trips', 'polls answered by a data frame the GW received before the poll timed out (0 without polling)');
INSERT INTO kpis VALUES ('repetitions', 'mean_poll_round_trip_ms', 'ms', 'mean time from the GW''s poll to the end of its answer at the GW, as the GW measures it (NULL without round trips)');
INSERT INTO kpis VALUES ('repetitions', 'max_poll_round_trip_ms', 'ms', 'longest poll round trip (NULL without round trips)');
INSERT INTO kpis VALUES ('repetitions', 'poll_timeouts', 'polls', 'polls the GW gave up after the poll timeout without an answer (0 without polling)');
INSERT INTO kpis VALUES ('repetitions', 'late_poll_answers', 'frames', 'answers the GW received after their poll had timed out: not round trips (0 without polling)');
INSERT INTO kpis VALUES ('repetitions', 'diverged', '0/1', '1 when a state''s squared norm passed run.divergence_threshold (points.divergence_threshold, default 1e10) or stopped being finite; the run goes on until a state is not finite');
INSERT INTO kpis VALUES ('repetitions', 'steps_simulated', 'steps', 'sampling periods simulated (fewer when a state stopped being finite)');
INSERT INTO kpis VALUES ('loop_results', 'mean_aoi', 'steps', 'mean age of information Δ[t] over the evaluation window (paper eqs. meanAoI, simAoI)');
INSERT INTO kpis VALUES ('loop_results', 'mean_mse', 'state²', 'mean MSE(Δ[t]) = tr Σ_e(Δ[t]) of the estimate at its AoI (paper eqs. mse, simMSE)');
INSERT INTO kpis VALUES ('loop_results', 'mean_nmse', '1', 'mean nMSE(Δ[t]), the MSE normalised by tr Σ (paper eq. normalizedMSE)');
INSERT INTO kpis VALUES ('loop_results', 'mean_estimation_error_sq', 'state²', 'mean squared estimation error ‖x[t] − x̂[t]‖² the run produced');
INSERT INTO kpis VALUES ('loop_results', 'mean_lqg_cost', 'xᵀQx', 'mean LQG stage cost x[t]ᵀQx[t] + u[t]ᵀRu[t] (paper eq. simLQG)');
INSERT INTO kpis VALUES ('loop_results', 'max_aoi', 'steps', 'largest age of information Δ[t] in the evaluation window');
INSERT INTO kpis VALUES ('loop_results', 'transmissions', 'frames', 'data frames the loop''s node sent over the whole run');
INSERT INTO kpis VALUES ('loop_results', 'deliveries', 'frames', 'the node''s data frames (updates) the GW received');
INSERT INTO kpis VALUES ('loop_results', 'collisions', 'frames', 'the node''s data frames lost to a collision at the GW');
INSERT INTO kpis VALUES ('loop_results', 'link_losses', 'frames', 'the node''s data frames lost on the link (medium reliability)');
INSERT INTO kpis VALUES ('loop_results', 'half_duplex_losses', 'frames', 'the node''s data frames lost because the GW was sending');
INSERT INTO kpis VALUES ('loop_results', 'delivery_share', '1', 'this loop''s share of all deliveries (they sum to 1 over loops)');
INSERT INTO protocols VALUES ('aloha', 'ALOHA', 'pure_aloha', '0', '', 'pure ALOHA: every sample is sent at once, without slots or ACKs');
INSERT INTO protocols VALUES ('slotted_aloha', 'SA', 'slotted_aloha', '0', '', 'slotted ALOHA: send the buffered update with probability p at each slot start (eq. AoISA)');
INSERT INTO protocols VALUES ('adra', 'ADRA', 'adra', '0', '', 'age-dependent random access: slotted ALOHA for nodes whose estimated AoI is at least delta, the AoI learnt from the gateway''s ACKs (eq. adrathreshold)');
INSERT INTO protocols VALUES ('round_robin', 'RR', 'beacon_schedule', '1', 'round_robin', 'round robin: the beacon gives the slots to the loops in id order, continuing across frames (eq. roundrobin)');
INSERT INTO protocols VALUES ('mef', 'MEF', 'beacon_schedule', '1', 'mef', 'maximum error first: the beacon''s schedule is filled greedily by the largest predicted error metric (eq. mef)');
INSERT INTO protocols VALUES ('wifresh', 'WiFresh', 'polling', '1', 'wifresh', 'WiFresh: poll the loop of largest channel reliability times estimated AoI (eq. wifresh, eq. channelrel)');
INSERT INTO protocols VALUES ('pmef', 'pMEF', 'polling', '1', 'pmef', 'polling maximum error first: poll the loop of largest channel reliability times normalised MSE at its estimated AoI (eq. polmef, eq. normalizedMSE)');
