// MSS: what concerns the library as a whole rather than one model or UGen: where a
// server finds the MSS plugins (pluginsFrom, for a build tree used before `make install`).

MSS {
	// Points server at the MSS plugins of a build tree (path: the build folder, or the
	// plugins folder inside it) and at SuperCollider's own plugins, through
	// server.options.ugenPluginsPath. It takes effect when the server boots: a running
	// server is told to reboot. Returns server.
	*pluginsFrom { |server, path|
		var dir = this.prPluginDir(path);
		server = server ? Server.default;
		server.options.ugenPluginsPath = this.pluginPaths(dir);
		if(server.serverRunning) {
			"MSS.pluginsFrom: % is running: reboot it (s.reboot) to load the plugins of %".format(server.name, dir).warn
		};
		^server
	}

	// The plugin folders for a server that loads MSS from dir: dir, then the core
	// plugins of this SuperCollider (the folders of them that exist here).
	*pluginPaths { |dir| ^[dir] ++ this.corePluginDirs }

	*corePluginDirs {
		^[Platform.resourceDir +/+ "plugins", "/usr/lib/SuperCollider/plugins", "/usr/local/lib/SuperCollider/plugins"]
			.select { |d| File.exists(d +/+ "BinaryOpUGens" ++ this.prPluginExtension) }.asSet.asArray.sort
	}

	*prPluginExtension { ^Platform.case(\osx, { ".scx" }, \windows, { ".scx" }, { ".so" }) }

	// The folder holding the MSS plugin: path/plugins or path; an Error when neither does.
	*prPluginDir { |path|
		var base, file = "MSS" ++ this.prPluginExtension;
		if(path.isNil) { Error("MSS.pluginsFrom: give the build folder, e.g. MSS.pluginsFrom(s, \"~/mss/build\")").throw };
		base = path.asString.standardizePath;
		[base +/+ "plugins", base].do { |d| if(File.exists(d +/+ file)) { ^d } };
		Error("MSS.pluginsFrom: no % in % or its plugins folder: build the plugins first (cmake --build %)".format(
			file, base, base)).throw
	}
}
