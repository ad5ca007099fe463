// Decode every message of an LCM log with the generated Java classes (the
// jar make builds) and LCM's own Java log reader; print how many of each
// type decoded, and fail on any that does not.
import java.io.IOException;
import java.io.PrintWriter;
import java.util.Locale;
import java.util.TreeMap;

import lcm.logging.Log;

public class Decode {
    public static void main(String[] args) throws IOException {
        TreeMap<String, Integer> counts = new TreeMap<>();
        int bad = 0, first = 0;
        PrintWriter rows = null, angles = null;
        while (args.length >= first + 2 && args[first].startsWith("--")) {
            if (args[first].equals("--centroids"))
                rows = new PrintWriter(args[first + 1]);
            else if (args[first].equals("--angles"))
                angles = new PrintWriter(args[first + 1]);
            else
                break;
            first += 2;
        }
        for (int a = first; a < args.length; a++) {
            String path = args[a];
            Log log = new Log(path, "r");
            while (true) {
                Log.Event ev;
                try {
                    ev = log.readNext();
                } catch (java.io.EOFException e) {
                    break;
                }
                String name = null;
                try {
                    switch (ev.channel) {
                    case "SKELETON": new sodnf.skeleton_t(ev.data); name = "skeleton_t"; break;
                    case "SODNF_MARKER": new sodnf.marker_t(ev.data); name = "marker_t"; break;
                    case "SODNF_ANGLES": {
                        // one message per arm: utime, body, side, mask, the valid angles
                        sodnf.arm_angles_t m = new sodnf.arm_angles_t(ev.data);
                        if (m.side != sodnf.arm_angles_t.RIGHT && m.side != sodnf.arm_angles_t.LEFT)
                            bad++;
                        if (angles != null) {
                            int mask = m.reject == 0 ? (m.valid_mask & 0x7f) : 0;
                            StringBuilder b = new StringBuilder();
                            b.append(m.utime).append(',').append(m.body_id).append(',')
                                .append(m.side == sodnf.arm_angles_t.LEFT ? "left" : "right").append(',').append(mask);
                            for (int k = 0; k < 7; k++)
                                b.append(',').append((mask >> k & 1) != 0 ? num(m.theta[k]) : "");
                            angles.println(b);
                        }
                        name = "arm_angles_t";
                        break;
                    }
                    case "SODNF_CENTROID": {
                        sodnf.centroid_t m = new sodnf.centroid_t(ev.data);
                        if (m.field_size <= 0 || m.place < -1 || !(m.novelty >= 0 && m.novelty <= 2))
                            bad++;
                        if (rows != null)
                            rows.println(m.demo_index + "," + m.place + "," + num(m.novelty) + "," + num(m.place_distance));
                        name = "centroid_t";
                        break;
                    }
                    case "SODNF_PLACES": {
                        sodnf.place_table_t m = new sodnf.place_table_t(ev.data);
                        for (int i = 1; i < m.num_places; i++)
                            if (m.id[i] <= m.id[i - 1])
                                bad++;
                        // each place's type is a place of the table
                        for (int i = 0; i < m.num_places; i++) {
                            boolean found = false;
                            for (int j = 0; j < m.num_places; j++)
                                found |= m.id[j] == m.type[i];
                            if (!found)
                                bad++;
                        }
                        name = "place_table_t";
                        break;
                    }
                    case "SODNF_FIELD": new sodnf.field_t(ev.data); name = "field_t"; break;
                    case "SODNF_STATUS": new sodnf.status_t(ev.data); name = "status_t"; break;
                    case "SODNF_PREDICTION": new sodnf.prediction_t(ev.data); name = "prediction_t"; break;
                    default: break;
                    }
                } catch (IOException e) {
                    bad++;
                }
                if (name != null)
                    counts.merge(name, 1, Integer::sum);
            }
            log.close();
        }
        for (String k : counts.keySet())
            System.out.println("java " + k + " " + counts.get(k));
        System.out.println("java undecodable " + bad);
        if (rows != null)
            rows.close();
        if (angles != null)
            angles.close();
        System.exit(bad > 0 || counts.size() < 7 ? 1 : 0);
    }

    static String num(double x) { return Double.isNaN(x) ? "" : String.format(Locale.ROOT, "%.6f", x); }
}
