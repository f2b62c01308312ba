// A C# consumer of libwavanim_c.so (P/Invoke): loads a clip, samples it at 20
// times, converts each pose to model space and prints every joint position
// ("time joint x y z"), as reference_pose.cpp does with the C++ runtime.
using System;
using System.Globalization;
using System.Runtime.InteropServices;

static class Wavanim {
  const string Lib = "wavanim_c";

  [StructLayout(LayoutKind.Sequential)]
  public struct Transform {
    [MarshalAs(UnmanagedType.ByValArray, SizeConst = 4)] public float[] Rotation;
    [MarshalAs(UnmanagedType.ByValArray, SizeConst = 3)] public float[] Translation;
    [MarshalAs(UnmanagedType.ByValArray, SizeConst = 3)] public float[] Scale;
  }

  [DllImport(Lib)] public static extern IntPtr wavanim_last_error();
  [DllImport(Lib)] public static extern int wavanim_clip_load_file([MarshalAs(UnmanagedType.LPUTF8Str)] string path, out IntPtr clip);
  [DllImport(Lib)] public static extern void wavanim_clip_destroy(IntPtr clip);
  [DllImport(Lib)] public static extern float wavanim_clip_duration(IntPtr clip);
  [DllImport(Lib)] public static extern int wavanim_skeleton_from_clip(IntPtr clip, out IntPtr skeleton);
  [DllImport(Lib)] public static extern void wavanim_skeleton_destroy(IntPtr skeleton);
  [DllImport(Lib)] public static extern int wavanim_skeleton_joint_count(IntPtr skeleton);
  [DllImport(Lib)] public static extern int wavanim_context_create(IntPtr clip, out IntPtr context);
  [DllImport(Lib)] public static extern void wavanim_context_destroy(IntPtr context);
  [DllImport(Lib)] public static extern int wavanim_sample(IntPtr clip, IntPtr skeleton, IntPtr context, float time, int loop,
                                                           [Out] Transform[] output, UIntPtr count);
  [DllImport(Lib)] public static extern int wavanim_local_to_model(IntPtr skeleton, [In] Transform[] local, [Out] float[] model, UIntPtr count);

  public static void Check(int status, string what) {
    if (status != 0) throw new Exception(what + ": " + Marshal.PtrToStringAnsi(wavanim_last_error()));
  }
}

static class Consumer {
  static int Main(string[] args) {
    if (args.Length != 1) {
      Console.Error.WriteLine("usage: Consumer.exe CLIP.wclip");
      return 2;
    }
    IntPtr clip, skeleton, context;
    Wavanim.Check(Wavanim.wavanim_clip_load_file(args[0], out clip), "load");
    Wavanim.Check(Wavanim.wavanim_skeleton_from_clip(clip, out skeleton), "skeleton");
    Wavanim.Check(Wavanim.wavanim_context_create(clip, out context), "context");
    int joints = Wavanim.wavanim_skeleton_joint_count(skeleton);
    var pose = new Wavanim.Transform[joints];
    var model = new float[16 * joints];
    float duration = Wavanim.wavanim_clip_duration(clip);
    for (int i = 0; i < 20; ++i) {
      float time = duration * i / 19.0f;
      Wavanim.Check(Wavanim.wavanim_sample(clip, skeleton, context, time, 1, pose, (UIntPtr)joints), "sample");
      Wavanim.Check(Wavanim.wavanim_local_to_model(skeleton, pose, model, (UIntPtr)joints), "local_to_model");
      for (int j = 0; j < joints; ++j)
        Console.WriteLine(string.Format(CultureInfo.InvariantCulture, "{0} {1} {2:R} {3:R} {4:R}", i, j, model[16 * j + 12],
                                        model[16 * j + 13], model[16 * j + 14]));
    }
    Wavanim.wavanim_context_destroy(context);
    Wavanim.wavanim_skeleton_destroy(skeleton);
    Wavanim.wavanim_clip_destroy(clip);
    return 0;
  }
}
