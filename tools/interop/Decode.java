// Decode every message of an LCM log with the generated Java classes (the
// jar make builds) and LCM's own Java log reader; print how many of each
// type decoded, and fail on any that does not.
import java.io.IOException;
import java.util.TreeMap;

import lcm.logging.Log;

public class Decode {
    public static void main(String[] args) throws IOException {
        TreeMap<String, Integer> counts = new TreeMap<>();
        int bad = 0;
        for (String path : args) {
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
                    case "SODNF_ANGLES": new sodnf.arm_angles_t(ev.data); name = "arm_angles_t"; break;
                    case "SODNF_CENTROID": {
                        sodnf.centroid_t m = new sodnf.centroid_t(ev.data);
                        if (m.field_size <= 0)
                            bad++;
                        name = "centroid_t";
                        break;
                    }
                    case "SODNF_FIELD": new sodnf.field_t(ev.data); name = "field_t"; break;
                    case "SODNF_STATUS": new sodnf.status_t(ev.data); name = "status_t"; break;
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
        System.exit(bad > 0 || counts.size() < 6 ? 1 : 0);
    }
}
